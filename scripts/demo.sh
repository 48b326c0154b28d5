#!/usr/bin/env bash
# The README's main job: the reproduction pipeline at SCALE=smoke (repro/Makefile): runs of
# the paper's protocol at two frictions and four stresses each, then postprocess, tabulate and
# the figures. A few minutes on 2 cores; a second call reuses finished runs.
# Override with SCALE=laptop bash scripts/demo.sh (about 2 hours) or SCALE=paper (a cluster).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
scale="${SCALE:-smoke}"
make -C "$root/repro" SCALE="$scale" -j "$(nproc)" >&2
bash "$root/repro/check_outputs.sh" "$scale"
out="$root/repro/out/$scale"
echo "Table (also $out/table.tsv):"
cat "$out/table.md"
echo "Figures: $out/fig2.png fig3.png fig4.png fig5.png (and .pdf)"
