#!/usr/bin/env bash
# One thread against two, for two builds (issue 11): bench_core's standard scene, each
# (build, N:mu_s, threads) run REPEATS times, interleaved so that the machine's drift hits all
# alike. Prints medians of particle-steps per second (millions) and the two-thread speed-up of
# each build.
# Usage: bash bench/threads_ab.sh OLD_BIN NEW_BIN [REPEATS] [CELLS...]   (a cell is N:mu_s)
# Prints the cores' distance (bench/core_to_core) before and after on stderr.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
old=${1:?usage: threads_ab.sh OLD_BIN NEW_BIN [REPEATS] [CELLS...]}
new=${2:?usage: threads_ab.sh OLD_BIN NEW_BIN [REPEATS] [CELLS...]}
repeats=${3:-5}
shift $(( $# > 3 ? 3 : $# ))
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(10000:0.5 10000:0.001)
source "$root/bench/lib.sh"
tmp=$(mktemp -d)
# How far apart the two cores are right now (a virtual machine's vCPUs move between sittings,
# and with them the two-thread figures: docs/performance.md, "Two threads without system
# calls"): the round trip through one cache line, before and after, on stderr.
core_distance() {
    local probe
    for probe in "$new/core_to_core" "$old/core_to_core"; do
        if [ -x "$probe" ]; then
            echo "threads_ab: $1: $("$probe" 20000 | awk -F'\t' '$1 == "round_trip_ns" {print "core-to-core round trip " $3 " ns"}')" >&2
            return
        fi
    done
}
core_distance before
trap 'core_distance after; rm -rf "$tmp"' EXIT
printf 'N\tmu_s\told_1\told_2\told_speedup\tnew_1\tnew_2\tnew_speedup\tnew_over_old_2\n'
for cell in "${cells[@]}"; do
    IFS=: read -r n mu <<< "$cell"
    for r in $(seq 1 "$repeats"); do
        for v in old new; do
            bin=$old; [ "$v" = new ] && bin=$new
            for t in 1 2; do
                "$bin/bench_core" --n "$n" --mu-s "$mu" --threads "$t" 2> /dev/null |
                    tail -1 | cut -f6 >> "$tmp/$v.$t"
            done
        done
    done
    o1=$(median < "$tmp/old.1"); o2=$(median < "$tmp/old.2")
    n1=$(median < "$tmp/new.1"); n2=$(median < "$tmp/new.2")
    awk -v n="$n" -v mu="$mu" -v o1="$o1" -v o2="$o2" -v n1="$n1" -v n2="$n2" 'BEGIN {
        printf "%s\t%s\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\n", n, mu, o1 / 1e6, o2 / 1e6,
            o2 / o1, n1 / 1e6, n2 / 1e6, n2 / n1, n2 / o2 }'
    rm -f "$tmp"/old.* "$tmp"/new.*
done
