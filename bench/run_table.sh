#!/usr/bin/env bash
# Runs bench_core over the table of issue 2 (N x mu_s x threads), R repeats each, and prints
# the median particle-steps/s per cell (millions). Usage: bench/run_table.sh [R] > table.tsv
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench="${FLOWARREST_BUILD_DIR:-$root/build}/bin/bench_core"
repeats="${1:-5}"
raw="$(mktemp)"
trap 'rm -f "$raw"' EXIT
for n in 10000 1000; do
    for mu in 0.5 0.001; do
        for threads in 1 2; do
            "$bench" --n "$n" --mu-s "$mu" --threads "$threads" --repeat "$repeats" 2>/dev/null |
                tail -n +2 >> "$raw"
        done
    done
done
printf 'N\tmu_s\tthreads\trepeats\tmedian_Mpsps\tmin_Mpsps\tmax_Mpsps\n'
sort -t $'\t' -k1,1nr -k2,2gr -k3,3n -k6,6g "$raw" | awk -F'\t' -v r="$repeats" '
    { key = $1 "\t" $2 "\t" $3; v[key, ++c[key]] = $6 / 1e6; if (!(key in seen)) { seen[key] = 1; order[++k] = key } }
    END { for (q = 1; q <= k; ++q) { key = order[q]; m = c[key];
            med = (m % 2) ? v[key, (m + 1) / 2] : 0.5 * (v[key, m / 2] + v[key, m / 2 + 1]);
            printf "%s\t%d\t%.2f\t%.2f\t%.2f\n", key, m, med, v[key, 1], v[key, m] } }'
