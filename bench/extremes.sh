#!/usr/bin/env bash
# Numerical stability at the extremes (issue 12): one run per case at N = 250 in the default
# cell (data/scenes/small.ini), tau_a/p_a = 0.1 unless the case says otherwise, seed 1.
# Every case must either give a record consistent with its neighbours (no NaN, phi and mu
# near the baseline's) or stop with one clear line and a nonzero exit. Times are shown in
# units of the pressure's own time scale, t sqrt(p_a / 1e-4), so that the p_a cases compare;
# for those cases t_max and the arrest thresholds are scaled the same way.
# Prints one TSV row per case: case, exit code, arrested, t_c (scaled), t_max (scaled), mu,
# phi, Z, wall_s, and the first line of stderr (or "-").
# Usage: bash bench/extremes.sh [CASE...]   (all cases: about 10 minutes on one core)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
base="--scene $root/data/scenes/small.ini --n 250 --seed 1"
# p_a cases: tau = 0.1 p; time and rate scaled by sqrt(p / 1e-4)
pressure_case() {
    awk -v p="$1" 'BEGIN { s = sqrt(p / 1e-4); printf "--p %g --tau %g --t-max %g --gamma-dot-min %g --mobile-gamma-dot %g", p, 0.1 * p, 2e4 / s, 1e-7 * s, 1e-6 * s }'
}
declare -A cases=(
    [baseline_mu1]="--mu-s 1 --tau 1e-5"
    [baseline_mu0.001]="--mu-s 0.001 --tau 1e-5"
    [mu_s_0]="--mu-s 0 --tau 1e-5"
    [mu_s_1e-6]="--mu-s 1e-6 --tau 1e-5"
    [mu_s_10]="--mu-s 10 --tau 1e-5"
    [p_1e-6]="--mu-s 1 $(pressure_case 1e-6)"
    [p_1e-2]="--mu-s 1 $(pressure_case 1e-2)"
    [width_0]="--mu-s 1 --tau 1e-5 --width 0"
    [width_0.4]="--mu-s 1 --tau 1e-5 --width 0.4"
    [dt_0.04]="--mu-s 1 --tau 1e-5 --dt 0.04"
    [dt_0.1]="--mu-s 1 --tau 1e-5 --dt 0.1"
    [dt_0.3]="--mu-s 1 --tau 1e-5 --dt 0.3"
    [dt_0.5]="--mu-s 1 --tau 1e-5 --dt 0.5"
    [dt_1]="--mu-s 1 --tau 1e-5 --dt 1"
    [dt_1.5]="--mu-s 1 --tau 1e-5 --dt 1.5"
    [ratio_1]="--mu-s 1 --tau 1e-4 --t-max 4000"
    [ratio_3]="--mu-s 1 --tau 3e-4 --t-max 4000"
)
order=(baseline_mu1 baseline_mu0.001 mu_s_0 mu_s_1e-6 mu_s_10 p_1e-6 p_1e-2 width_0 width_0.4
    dt_0.04 dt_0.1 dt_0.3 dt_0.5 dt_1 dt_1.5 ratio_1 ratio_3)
[ $# -eq 0 ] || order=("$@")
printf 'case\texit\tarrested\tt_c_scaled\tt_max_scaled\tmu\tphi\tZ\twall_s\tstderr\n'
for c in "${order[@]}"; do
    [ -n "${cases[$c]:-}" ] || { echo "extremes.sh: unknown case $c" >&2; exit 2; }
    code=0
    extra=""
    [[ "${cases[$c]}" == *--t-max* ]] || extra="--t-max 2e4"
    # shellcheck disable=SC2086
    "$bin/simulate" $base ${cases[$c]} $extra > "$tmp/rec" 2> "$tmp/err" || code=$?
    msg=$(head -1 "$tmp/err" | cut -c1-160)
    [ -n "$msg" ] || msg="-"
    if [ "$code" -eq 0 ]; then
        awk -F'\t' -v c="$c" -v m="$msg" '{ s = sqrt($3 / 1e-4);
            printf "%s\t0\t%s\t%.0f\t%.0f\t%.4f\t%.4f\t%.2f\t%.1f\t%s\n", c, $6, $7 * s, $8 * s, $9, $10, $11, $13, m }' "$tmp/rec"
    else
        printf '%s\t%s\t-\t-\t-\t-\t-\t-\t-\t%s\n' "$c" "$code" "$msg"
    fi
done
