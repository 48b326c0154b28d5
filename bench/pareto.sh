#!/usr/bin/env bash
# The speed-accuracy Pareto figure (issue 12) from what docs/speed-accuracy.md measured; no
# new simulation (about 10 s):
#   bash bench/pareto.sh [OUT_DIR]      (default docs/results/speed-accuracy; figure in
#                                        docs/figures/pareto.png)
# Left: the time step, cost per run (steps, relative to dt = 0.02) against the largest shift
# of phi, mu or the log-spread of t_c, in units of the reference group's 95% statistical
# half-width (below 1: inside the statistics a 24-seed group has anyway). Right: replicas
# per ratio, particle-steps against the 95% half-width of mu_c (bench/replicas_resamples.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out=${1:-$root/docs/results/speed-accuracy}
figure=$root/docs/figures/pareto
d=$root/docs/results/speed-accuracy
ref=$d/laptop_mu1_ratio0.3_dt0.02_reference.tsv
{
    printf 'dt\tcost\tphi_shift\tmu_shift\tsd_ln_tc_shift\tworst\n'
    printf '0.02\t1\t0\t0\t0\t0\n'
    for dt in 0.06 0.08; do
        bash "$root/bench/compare_settings.sh" "$ref" "$d/laptop_mu1_ratio0.3_dt$dt.tsv" |
            awk -F'\t' -v dt="$dt" 'NR == 2 {
                split($3, p, /[][, ]+/); split($6, m, /[][, ]+/); split($10, s, "/")
                hp = (p[3] - p[2]) / 2; hm = (m[3] - m[2]) / 2
                hs = 1.96 * s[1] / sqrt(2 * (24 - 1))     # standard error of a standard deviation
                ep = ($4 - p[1]) / hp; em = ($7 - m[1]) / hm; es = (s[2] - s[1]) / hs
                ep = ep < 0 ? -ep : ep; em = em < 0 ? -em : em; es = es < 0 ? -es : es
                w = ep > em ? ep : em; w = w > es ? w : es
                printf "%s\t%.3f\t%.2f\t%.2f\t%.2f\t%.2f\n", dt, 1 / $13, ep, em, es, w }'
    done
} > "$out/pareto_dt.tsv"
bash "$root/bench/replicas_resamples.sh" | awk '/^# resamples/ { exit } !/^#/' > "$out/pareto_replicas.tsv"
gnuplot <<GP
set terminal pngcairo size 1000,420 font ",10"
set output "$figure.png"
set multiplot layout 1,2
set datafile separator "\t"
set key top right
set logscale x
set grid
set title "time step (mu_s = 1, N = 1000, ratio 0.3, 24 seeds)"
set xlabel "cost per run, relative to dt = 0.02 (steps)"
set ylabel "largest shift / reference 95% half-width"
set xrange [0.2:1.5]
set yrange [0:2]
plot 1 w l dt 2 lc "gray" t "statistical 95% half-width", \
     "$out/pareto_dt.tsv" u 2:6:(sprintf("dt %s", stringcolumn(1))) skip 1 w labels offset 0,1 notitle, \
     "" u 2:6 skip 1 w p pt 7 ps 1.5 t "phi, mu or sd ln t_c"
set title "replicas per ratio (mu_s = 1, N = 1000, 11 ratios)"
set xlabel "particle-steps"
set ylabel "95% half-width of mu_c"
set xrange [1e10:2e11]
set yrange [0:0.08]
plot 0.03 w l dt 2 lc "gray" t "issue 10 target 0.03", \
     "$out/pareto_replicas.tsv" u 3:6:(sprintf("%s seeds", stringcolumn(1))) skip 1 w labels offset 0,1 notitle, \
     "" u 3:6 skip 1 w lp pt 7 ps 1.5 t "censored log-normal fit"
unset multiplot
GP
echo "wrote $out/pareto_dt.tsv, $out/pareto_replicas.tsv, $figure.png"
