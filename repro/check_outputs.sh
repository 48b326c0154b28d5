#!/usr/bin/env bash
# Checks that a pipeline run produced every figure (PNG and PDF, non-empty) and the table
# (TSV with one row per friction, Markdown). Usage: repro/check_outputs.sh SCALE
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/repro/out/${1:-smoke}"
status=0
for f in fig2 fig3 fig4 fig5; do
    for ext in png pdf; do
        if [ ! -s "$out/$f.$ext" ]; then echo "check_outputs: missing or empty $out/$f.$ext" >&2; status=1; fi
    done
done
for f in table.tsv table.md ensemble.tsv powerlaw.tsv runs.tsv flow_state.tsv boundary_flow.tsv boundary_arrest.tsv \
         collapse_time.tsv powerlaw_t0.tsv table_t0.tsv; do
    if [ ! -s "$out/$f" ]; then echo "check_outputs: missing or empty $out/$f" >&2; status=1; fi
done
frictions=$(tail -n +3 "$out/table.tsv" | wc -l)
if [ "$frictions" -lt 2 ]; then echo "check_outputs: table.tsv has $frictions friction rows" >&2; status=1; fi
# The statistics redone from the records alone (repro/tables_from_records.sh) must give the
# same tables as the pipeline that made the runs.
redo=$(mktemp -d)
if bash "$root/repro/tables_from_records.sh" "${1:-smoke}" "$out/runs.tsv" "$redo" \
        "${FLOWARREST_BUILD_DIR:-$root/build}/bin" > "$redo.log" 2>&1; then
    for f in groups.tsv ensemble.tsv powerlaw.tsv table.tsv table.md; do
        if ! cmp -s <(grep -v '^#' "$out/$f") <(grep -v '^#' "$redo/$f"); then
            echo "check_outputs: $f redone from runs.tsv differs from the pipeline's" >&2
            status=1
        fi
    done
else
    echo "check_outputs: repro/tables_from_records.sh failed (log: $redo.log)" >&2
    status=1
fi
rm -rf "$redo"
[ $status -eq 0 ] && echo "check_outputs: all figures and the table are in $out" >&2
exit $status
