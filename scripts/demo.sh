#!/usr/bin/env bash
# The README's main job. Until `simulate` exists (issue 3) it runs what is built: the DEM-core
# benchmark on its standard scene (N = 1000, about half a minute), then postprocess on a
# censored sample of arrest times shipped in tests/data (fit, model comparison, bootstrap).
# Output: TSV on stdout; timings per part of the step on stderr.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
sample="$root/tests/data/lognormal_half_censored.tsv"
echo "== DEM core benchmark (docs/performance.md)" >&2
"$bin/bench_core" --n 1000 --mu-s 0.5
echo "== postprocess on $sample (docs/statistics.md)" >&2
"$bin/postprocess" lognormal "$sample"
"$bin/postprocess" compare "$sample"
"$bin/postprocess" bootstrap --resamples 100000 --seed 1 "$sample"
