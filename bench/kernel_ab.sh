#!/usr/bin/env bash
# The compacting contact kernel against the reference kernel (issue 11), on bench_core's
# standard scene: for each (N, mu_s, threads) the two kernels run alternately REPEATS times
# in the same sitting, so that the machine's drift hits both alike. Prints one row per cell:
# medians of particle-steps per second (millions) and of force-loop seconds, and the ratios.
# Usage: bash bench/kernel_ab.sh [REPEATS] [CELLS...]   (a cell is N:mu_s:threads)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
repeats=${1:-3}
shift || true
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(10000:0.5:1 10000:0.001:1 1000:0.5:1 1000:0.001:1 10000:0.5:2)
source "$root/bench/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf 'N\tmu_s\tthreads\treference_Mps\tcompact_Mps\tratio\treference_force_s\tcompact_force_s\tforce_ratio\n'
for cell in "${cells[@]}"; do
    IFS=: read -r n mu threads <<< "$cell"
    for r in $(seq 1 "$repeats"); do
        for kernel in reference compact; do
            "$bin/bench_core" --n "$n" --mu-s "$mu" --threads "$threads" --kernel "$kernel" \
                > "$tmp/out" 2> "$tmp/err"
            tail -1 "$tmp/out" | cut -f6 >> "$tmp/$kernel.rate"
            grep -o 'seconds in forces [0-9.]*' "$tmp/err" | awk '{print $4}' >> "$tmp/$kernel.force"
        done
    done
    ref=$(median < "$tmp/reference.rate"); new=$(median < "$tmp/compact.rate")
    ref_f=$(median < "$tmp/reference.force"); new_f=$(median < "$tmp/compact.force")
    awk -v n="$n" -v mu="$mu" -v t="$threads" -v a="$ref" -v b="$new" -v fa="$ref_f" -v fb="$new_f" \
        'BEGIN {printf "%s\t%s\t%s\t%.2f\t%.2f\t%.2f\t%.3f\t%.3f\t%.2f\n", n, mu, t, a/1e6, b/1e6, b/a, fa, fb, fa/fb}'
    rm -f "$tmp"/*.rate "$tmp"/*.force
done
