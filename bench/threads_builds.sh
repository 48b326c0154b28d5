#!/usr/bin/env bash
# One and two threads of several builds, interleaved repeat by repeat (issue 11):
# bench_core's standard scene at N = 1e4, 2000 steps. One row per run (the rate and the
# "seconds in" breakdown), and per repeat a comment row with the cores' round trip before it.
# Summarise with bench/threads_builds_summary.py; the first build is the reference.
# A build may carry bench_core options after a comma (one binary, two settings):
#   bash bench/threads_builds.sh 0.5 8 pairs=build/bin,"--balance pairs" time=build/bin
# Usage: bash bench/threads_builds.sh MU_S REPEATS NAME=BIN_DIR[,OPTIONS] [...]
set -euo pipefail
usage='usage: threads_builds.sh MU_S REPEATS NAME=BIN_DIR[,OPTIONS] [NAME=BIN_DIR[,OPTIONS] ...]'
mu=${1:?$usage}
repeats=${2:?$usage}
shift 2
[ $# -ge 1 ] || { echo "threads_builds: $usage" >&2; exit 2; }
probe=
for nb in "$@"; do
    bin=${nb#*=}
    [ "$bin" != "$nb" ] || { echo "threads_builds: '$nb' is not NAME=BIN_DIR" >&2; exit 2; }
    bin=${bin%%,*}
    [ -x "$bin/bench_core" ] || { echo "threads_builds: no bench_core in $bin" >&2; exit 2; }
    [ -z "$probe" ] && [ -x "$bin/core_to_core" ] && probe=$bin/core_to_core
done
[ -n "$probe" ] || { echo "threads_builds: no core_to_core in any build" >&2; exit 2; }
printf 'mu_s\trepeat\tbuild\tthreads\tparticle_steps_per_s\tforces_s\tneighbors_s\tintegration_s\n'
for r in $(seq 1 "$repeats"); do
    echo "# round_trip_ns $("$probe" 5000 | awk -F'\t' '$1 == "round_trip_ns" {print $3}')"
    for nb in "$@"; do
        name=${nb%%=*}
        bin=${nb#*=}
        options=
        case $bin in *,*) options=${bin#*,} ;; esac
        bin=${bin%%,*}
        for t in 1 2; do
            # shellcheck disable=SC2086 # the options are words
            out=$("$bin/bench_core" --n 10000 --mu-s "$mu" --threads "$t" --steps 2000 $options 2>&1)
            rate=$(echo "$out" | grep -A1 '^N' | tail -1 | cut -f6)
            parts=$(echo "$out" | sed -n 's/.*seconds in forces \([0-9.]*\), neighbors \([0-9.]*\), integration \([0-9.]*\).*/\1\t\2\t\3/p')
            printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$mu" "$r" "$name" "$t" "$rate" "$parts"
        done
    done
done
