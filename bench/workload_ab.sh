#!/usr/bin/env bash
# The real workload before and after a change (issue 11): two builds of simulate run the same
# runs alternately, REPEATS times, in one sitting, so the machine's drift hits both alike.
#   laptop: the laptop scene (data/scenes/laptop.ini: N = 1000, mu_s = 1, tau_a/p_a = 0.3,
#           seed 1) from the dilute start to arrest (or t_max = 2e4);
#   n1e4:   N = 1e4 in the same scene over its first 1e5 steps (t_max = 2000, dt = 0.02).
# The two builds may follow different trajectories (their last bits differ: docs/performance.md),
# so a run's cost is compared per step: wall_s / steps from the record, medians over repeats.
# Also prints the peak resident memory of each run (GNU time), for memory per particle.
# OLD_OPTIONS / NEW_OPTIONS (environment) add simulate options to one side, e.g. one build
# against itself without and with a feature: OLD_OPTIONS="--inner-skin 0".
# Usage: bash bench/workload_ab.sh OLD_BIN NEW_BIN [REPEATS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
old="${1:?usage: workload_ab.sh OLD_BIN NEW_BIN [REPEATS]}"
new="${2:?usage: workload_ab.sh OLD_BIN NEW_BIN [REPEATS]}"
repeats=${3:-3}
source "$root/bench/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scene="$root/data/scenes/laptop.ini"
declare -A args=(
    [laptop]="--scene $scene --mu-s 1 --tau 3e-5 --seed 1"
    [n1e4]="--scene $scene --n 10000 --mu-s 1 --tau 3e-5 --seed 1 --t-max 2000")
printf 'workload\tsteps_old\tsteps_new\told_us_per_step\tnew_us_per_step\tspeedup\told_wall_s\tnew_wall_s\tnew_peak_MiB\n'
for w in laptop n1e4; do
    for r in $(seq 1 "$repeats"); do
        for v in old new; do
            bin=$old
            extra=${OLD_OPTIONS:-}
            if [ "$v" = new ]; then bin=$new; extra=${NEW_OPTIONS:-}; fi
            # shellcheck disable=SC2086
            /usr/bin/time -f '%M' -o "$tmp/mem" "$bin/simulate" ${args[$w]} $extra > "$tmp/rec"
            awk -F'\t' '{print $12, $13, 1e6 * $13 / $12}' "$tmp/rec" >> "$tmp/$v"
            cat "$tmp/mem" >> "$tmp/$v.mem"
        done
    done
    so=$(awk '{print $1}' "$tmp/old" | median); sn=$(awk '{print $1}' "$tmp/new" | median)
    uo=$(awk '{print $3}' "$tmp/old" | median); un=$(awk '{print $3}' "$tmp/new" | median)
    wo=$(awk '{print $2}' "$tmp/old" | median); wn=$(awk '{print $2}' "$tmp/new" | median)
    mem=$(median < "$tmp/new.mem")
    awk -v w="$w" -v so="$so" -v sn="$sn" -v uo="$uo" -v un="$un" -v wo="$wo" -v wn="$wn" -v m="$mem" \
        'BEGIN {printf "%s\t%d\t%d\t%.1f\t%.1f\t%.2f\t%.1f\t%.1f\t%.1f\n", w, so, sn, uo, un, uo/un, wo, wn, m/1024}'
    rm -f "$tmp"/old* "$tmp"/new*
done
