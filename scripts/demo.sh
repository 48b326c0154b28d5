#!/usr/bin/env bash
# The README's main job, until the make pipeline of issue 5 exists: the DEM-core benchmark on
# its standard scene (N = 1000), four short runs of the paper's protocol (200 spheres,
# mu_s = 1, tau_a = 0.5e-5, data/scenes/small.ini) gathered by postprocess ensemble, then
# postprocess on a censored sample shipped in tests/data. About two minutes on 2 cores.
# Output: TSV on stdout; timings per part of the step on stderr.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
sample="$root/tests/data/lognormal_half_censored.tsv"
echo "== DEM core benchmark (docs/performance.md)" >&2
"$bin/bench_core" --n 1000 --mu-s 0.5
echo "== simulate: 4 seeds, N = 200, mu_s = 1, tau_a = 0.5e-5 (docs/simulate.md)" >&2
runs="$(mktemp)"
trap 'rm -f "$runs" "$runs".*' EXIT
for seed in 1 2 3 4; do
    "$bin/simulate" --scene "$root/data/scenes/small.ini" --n 200 --mu-s 1 --tau 0.5e-5 --seed "$seed" \
        --t-max 3e4 > "$runs.$seed" &
done
wait
{ printf 'mu_s\ttau_a\tp_a\tN\tseed\tarrested\tt_c\tt_max\tmu\tphi\tZ\tsteps\twall_s\n'; cat "$runs".?; } > "$runs"
cat "$runs"
"$bin/postprocess" ensemble --resamples 10000 "$runs"
echo "== postprocess on $sample (docs/statistics.md)" >&2
"$bin/postprocess" lognormal "$sample"
"$bin/postprocess" compare "$sample"
"$bin/postprocess" bootstrap --resamples 100000 --seed 1 "$sample"
