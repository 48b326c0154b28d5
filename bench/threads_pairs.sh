#!/usr/bin/env bash
# One row per repeat of one and two threads for two builds, interleaved, with the cores'
# distance before and after (issue 11): bench_core's standard scene at N = 1e4 for STEPS steps.
# The two-thread figure on a shared VM swings with the host, so keep every pair and summarise
# them afterwards (bench/threads_pairs_summary.py): the ratio of each repeat's pair, and the
# best runs (the host's quiet moments).
# Usage: bash bench/threads_pairs.sh OLD_BIN NEW_BIN MU_S REPEATS [STEPS]
set -euo pipefail
old=${1:?usage: threads_pairs.sh OLD_BIN NEW_BIN MU_S REPEATS [STEPS]}
new=${2:?usage: threads_pairs.sh OLD_BIN NEW_BIN MU_S REPEATS [STEPS]}
mu=${3:?usage: threads_pairs.sh OLD_BIN NEW_BIN MU_S REPEATS [STEPS]}
repeats=${4:?usage: threads_pairs.sh OLD_BIN NEW_BIN MU_S REPEATS [STEPS]}
steps=${5:-2000}
for b in "$old" "$new"; do
    [ -x "$b/bench_core" ] || { echo "threads_pairs: no bench_core in $b" >&2; exit 2; }
done
probe=$new/core_to_core
[ -x "$probe" ] || probe=$old/core_to_core
[ -x "$probe" ] || { echo "threads_pairs: no core_to_core in $new or $old" >&2; exit 2; }
distance() { "$probe" 5000 | awk -F'\t' '$1 == "round_trip_ns" {print $3}'; }
rate() { "$1/bench_core" --n 10000 --mu-s "$mu" --threads "$2" --steps "$steps" 2> /dev/null | tail -1 | cut -f6; }
printf 'mu_s\trepeat\tround_trip_ns_before\tround_trip_ns_after\told_1\told_2\tnew_1\tnew_2\n'
for r in $(seq 1 "$repeats"); do
    before=$(distance)
    o1=$(rate "$old" 1); o2=$(rate "$old" 2); n2=$(rate "$new" 2); n1=$(rate "$new" 1)
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$mu" "$r" "$before" "$(distance)" "$o1" "$o2" "$n1" "$n2"
done
