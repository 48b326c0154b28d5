#!/usr/bin/env bash
# Two variants of bench_core's standard scene against each other (issue 11): for each
# (N, mu_s, threads) the two option sets run alternately REPEATS times in the same sitting, so
# that the machine's drift hits both alike. Prints one row per cell: medians of particle-steps
# per second (millions), of force-loop and of neighbour seconds, and the ratios B / A.
# Usage: bash bench/core_ab.sh REPEATS "A OPTIONS" "B OPTIONS" [CELLS...]   (N:mu_s:threads)
#   bash bench/core_ab.sh 3 "--kernel reference" "--kernel compact"     # bench/kernel_ab.sh
#   bash bench/core_ab.sh 3 "--inner-skin 0" ""                          # bench/inner_list_ab.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
repeats=${1:?usage: core_ab.sh REPEATS "A OPTIONS" "B OPTIONS" [CELLS...]}
a_options=${2?}
b_options=${3?}
shift 3
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(10000:0.5:1 10000:0.001:1 1000:0.5:1 1000:0.001:1 10000:0.5:2)
source "$root/bench/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf 'N\tmu_s\tthreads\tA_Mps\tB_Mps\tratio\tA_force_s\tB_force_s\tforce_ratio\tA_neighbor_s\tB_neighbor_s\n'
for cell in "${cells[@]}"; do
    IFS=: read -r n mu threads <<< "$cell"
    for r in $(seq 1 "$repeats"); do
        for v in A B; do
            opts=$a_options
            [ "$v" = B ] && opts=$b_options
            # shellcheck disable=SC2086 # the option strings are word lists
            "$bin/bench_core" --n "$n" --mu-s "$mu" --threads "$threads" $opts \
                > "$tmp/out" 2> "$tmp/err"
            tail -1 "$tmp/out" | cut -f6 >> "$tmp/$v.rate"
            grep -o 'seconds in forces [0-9.]*' "$tmp/err" | awk '{print $4}' >> "$tmp/$v.force"
            grep -o 'neighbors [0-9.]*' "$tmp/err" | awk '{print $2}' >> "$tmp/$v.nb"
        done
    done
    a=$(median < "$tmp/A.rate"); b=$(median < "$tmp/B.rate")
    fa=$(median < "$tmp/A.force"); fb=$(median < "$tmp/B.force")
    na=$(median < "$tmp/A.nb"); nb=$(median < "$tmp/B.nb")
    awk -v n="$n" -v mu="$mu" -v t="$threads" -v a="$a" -v b="$b" -v fa="$fa" -v fb="$fb" \
        -v na="$na" -v nb="$nb" 'BEGIN {printf "%s\t%s\t%s\t%.2f\t%.2f\t%.2f\t%.3f\t%.3f\t%.2f\t%.3f\t%.3f\n",
        n, mu, t, a/1e6, b/1e6, b/a, fa, fb, fa/fb, na, nb}'
    rm -f "$tmp"/*.rate "$tmp"/*.force "$tmp"/*.nb
done
