#!/usr/bin/env bash
# The strain-rate noise floor of an arrested packing against N (docs/simulate.md, "The noise
# floor after arrest"). mu_s = 1, tau_a = 0.1 p_a, the default cell; each run goes to arrest
# under a loose threshold (5e-7, so that t_c is found whatever the floor), is held 5000 tau0,
# and the floor is the median of the full rate sqrt(2 D:D) (and of the deviatoric one) over
# t_c + 1000 .. t_c + 5000, sampled every 20 tau0. Seeds 1-2 at N = 150, 300, 500, 1000 and
# seed 1 at N = 10000 (about 15 minutes of one core: ~7e9 particle-steps).
# Usage: bash bench/noise_floor.sh [OUT_DIR]   (runs already in OUT_DIR are kept)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
work="${1:-$(mktemp -d)}"
mkdir -p "$work"
cases="10000:1 1000:1 1000:2 500:1 500:2 300:1 300:2 150:1 150:2"
for c in $cases; do
    IFS=: read -r n seed <<< "$c"
    [ -s "$work/$n.$seed.rec" ] && continue
    echo "$bin/simulate --n $n --mu-s 1 --tau 1e-5 --seed $seed --gamma-dot-min 5e-7 --t-max 4e4 --hold-time 5000 --sampling linear --sample-interval 20 --timeseries $work/$n.$seed.series > $work/$n.$seed.rec"
done | xargs -P "${JOBS:-$(nproc)}" -I{} sh -c '{}'
printf 'N\tseed\tt_c\tphi\tmu\tfloor_full\tfloor_deviatoric\n'
for c in $cases; do
    IFS=: read -r n seed <<< "$c"
    tc=$(cut -f7 "$work/$n.$seed.rec")
    rec=$(cut -f7,9,10 "$work/$n.$seed.rec" | awk '{ printf "%.0f\t%.4f\t%.3f", $1, $3, $2 }')
    median_of() { # column of the series over the hold
        awk -v tc="$tc" -v col="$1" '!/^#/ && $1 != "t" && $1 > tc + 1000 { print $col }' \
            "$work/$n.$seed.series" | sort -g |
            awk '{ v[NR] = $1 } END { if (NR) printf "%.2e", v[int((NR + 1) / 2)]; else printf "NA" }'
    }
    floors="$(median_of 4)\t$(median_of 2)"
    printf '%s\t%s\t%s\t%b\n' "$n" "$seed" "$rec" "$floors"
done
