#!/usr/bin/env bash
# Neighbour skin and sort interval against cost (issue 12). Neither changes the model, only
# when the list is rebuilt and the particles renumbered, and so the order of summation (the
# trajectories differ in the last bits, then chaotically): cost is what they trade. The laptop
# scene (N = 1000, mu_s = 1, tau_a/p_a = 0.3, seed 1) from the dilute start to t = T_MAX, each
# setting REPEATS times, interleaved; medians of microseconds per step (the record's wall_s /
# steps) and the ratio to the default (skin 0.2, sort interval 1000).
# Usage: bash bench/skin_sort_cost.sh [REPEATS] [T_MAX]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
repeats=${1:-3}
t_max=${2:-4000}
source "$root/bench/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
settings=("0.2 1000" "0.1 1000" "0.3 1000" "0.4 1000" "0.6 1000" "0.2 0" "0.2 100" "0.2 10000")
steps_col=$(bash "$root/repro/record.sh" column "$bin" steps)
wall_col=$(bash "$root/repro/record.sh" column "$bin" wall_s)
for r in $(seq 1 "$repeats"); do
    for k in "${!settings[@]}"; do
        read -r skin sort <<< "${settings[$k]}"
        "$bin/simulate" --scene "$root/data/scenes/laptop.ini" --mu-s 1 --tau 3e-5 --seed 1 \
            --t-max "$t_max" --skin "$skin" --sort-interval "$sort" |
            awk -F'\t' -v s="$steps_col" -v w="$wall_col" '{ print 1e6 * $w / $s }' >> "$tmp/$k"
    done
done
printf 'skin\tsort_interval\tus_per_step\tcost_relative\n'
base=$(median < "$tmp/0")
for k in "${!settings[@]}"; do
    read -r skin sort <<< "${settings[$k]}"
    m=$(median < "$tmp/$k")
    awk -v a="$skin" -v b="$sort" -v m="$m" -v base="$base" \
        'BEGIN { printf "%s\t%s\t%.1f\t%.2f\n", a, b, m, m / base }'
done
