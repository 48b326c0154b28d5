#!/usr/bin/env bash
# The critical-state fits of a mu_of_i.sh table (issue 10), over the runs that kept flowing
# with I <= I_MAX and an applied ratio in [RATIO_MIN, RATIO_MAX] (gnuplot's Levenberg-
# Marquardt, unweighted; the asymptotic standard errors, scaled by the residuals):
#   mu(I) = mu_1 + (mu_2 - mu_1) / (1 + I_0 / I),  a straight line mu = mu_1 + c I,
#   phi(I) = phi_1 - b I.
# --means first prints, per ratio, the runs, how many arrested, and the mean I, phi and
# measured mu of the flowing ones.
#   bash bench/mu_of_i_fit.sh [--means] TABLE [I_MAX=0.5] [RATIO_MIN=0] [RATIO_MAX=inf]
set -euo pipefail
means=0
[ "${1:-}" = "--means" ] && { means=1; shift; }
table=${1:?usage: mu_of_i_fit.sh [--means] TABLE [I_MAX] [RATIO_MIN] [RATIO_MAX]}
i_max=${2:-0.5}
lo=${3:-0}
hi=${4:-1e300}
if [ "$means" = 1 ]; then
    printf 'ratio\truns\tarrested\tI\tphi\tmu_measured\n'
    awk -F'\t' 'NR > 1 { n[$1]++; a[$1] += $3; if ($3 == 0) { f[$1]++; i[$1] += $4; p[$1] += $6; m[$1] += $7 } }
        END { for (r in n) if (f[r]) printf "%s\t%d\t%d\t%.4f\t%.4f\t%.4f\n", r, n[r], a[r], i[r] / f[r], p[r] / f[r], m[r] / f[r]
                           else printf "%s\t%d\t%d\tNA\tNA\tNA\n", r, n[r], a[r] }' \
        "$table" | sort -g
fi
flowing=$(mktemp)
trap 'rm -f "$flowing"' EXIT
awk -F'\t' -v m="$i_max" -v lo="$lo" -v hi="$hi" 'NR > 1 && $3 == 0 && $4 <= m && $1 >= lo && $1 <= hi' \
    "$table" > "$flowing"
[ "$(wc -l < "$flowing")" -ge 4 ] || { echo "mu_of_i_fit.sh: fewer than 4 flowing runs, no fit" >&2; exit 1; }
gnuplot <<GP
stats "$flowing" u 4 nooutput
set fit quiet
set fit logfile "/dev/null"
set fit errorvariables
m1 = 0.35; m2 = 0.8; i0 = 0.3
mu(x) = m1 + (m2 - m1) / (1 + i0 / x)
fit mu(x) "$flowing" u 4:1 via m1, m2, i0
a = 0.35; c = 1
line(x) = a + c * x
fit line(x) "$flowing" u 4:1 via a, c
phi1 = 0.6; b = 0.3
ph(x) = phi1 - b * x
fit ph(x) "$flowing" u 4:6 via phi1, b
print sprintf("# fits over %d flows with I <= %s", STATS_records, "$i_max")
print sprintf("# fit mu(I): mu_1 %.4f +- %.4f, mu_2 %.3f +- %.3f, I_0 %.3f +- %.3f", m1, m1_err, m2, m2_err, i0, i0_err)
print sprintf("# fit line: mu_1 %.4f +- %.4f, slope %.3f +- %.3f", a, a_err, c, c_err)
print sprintf("# fit phi(I): phi_1 %.4f +- %.4f, b %.3f +- %.3f", phi1, phi1_err, b, b_err)
GP
