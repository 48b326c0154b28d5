#!/usr/bin/env bash
# The speed-accuracy Pareto figure (issue 12) from the records docs/speed-accuracy.md
# measured; no new simulation (about 10 s):
#   bash bench/pareto.sh [OUT_DIR]      (default docs/results/speed-accuracy; figure in
#                                        docs/figures/pareto.png)
# Left: every knob measured on the laptop scene (mu_s = 1, N = 1000, ratio 0.3), each setting
# against its knob's reference on the same seeds (the time step against the finest, dt = 0.005;
# N against 1000; the threshold against the lowest usable, 7e-8; the sustain time against
# the longest, 200 tau0). x: particle-steps per run relative to the default setting; y: the
# largest shift of phi, mu, ln(median t_c) or the standard deviation of ln t_c, in units of the
# reference group's 95% statistical half-width (below 1: inside the statistics the reference
# group has anyway). Right: replicas per ratio, particle-steps against the 95% half-width of
# mu_c (bench/replicas_resamples.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out=${1:-$root/docs/results/speed-accuracy}
figure=$root/docs/figures/pareto
d=$root/docs/results/speed-accuracy/laptop_mu1_ratio0.3
# knob setting reference candidate default: one row per candidate
shift_row() {
    awk -F'\t' -v knob="$1" -v setting="$2" '
        FNR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; f++; next }
        { cost[f] += $c["N"] * $c["steps"]; runs[f]++
          if ($c["arrested"] == 1) { a[f]++; k = a[f]
              P[f, k] = $c["phi"]; M[f, k] = $c["mu"]; T[f, k] = log($c["t_c"]) } }
        function mean(g, X,    s, k) { s = 0; for (k = 1; k <= a[g]; k++) s += X[g, k]; return s / a[g] }
        function sd(g, X, m,    s, k) { s = 0; for (k = 1; k <= a[g]; k++) s += (X[g, k] - m)^2; return sqrt(s / (a[g] - 1)) }
        function median(g,    k, j, x, n, v) { n = a[g]; for (k = 1; k <= n; k++) v[k] = T[g, k]
            for (k = 2; k <= n; k++) { x = v[k]; for (j = k - 1; j >= 1 && v[j] > x; j--) v[j + 1] = v[j]; v[j + 1] = x }
            return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2 }
        function ab(x) { return x < 0 ? -x : x }
        END {
            n = a[1]; mp = mean(1, P); mm = mean(1, M); ml = mean(1, T)
            sp = sd(1, P, mp); sm = sd(1, M, mm); sl = sd(1, T, ml)
            ep = ab(mean(2, P) - mp) / (1.96 * sp / sqrt(n))
            em = ab(mean(2, M) - mm) / (1.96 * sm / sqrt(n))
            et = ab(median(2) - median(1)) / (1.96 * sl / sqrt(n))      # ln median ~ mean ln t_c
            es = ab(sd(2, T, mean(2, T)) - sl) / (1.96 * sl / sqrt(2 * (n - 1)))
            w = ep; if (em > w) w = em; if (et > w) w = et; if (es > w) w = es
            printf "%s\t%s\t%.3f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%d/%d\n", knob, setting,
                   (cost[2] / runs[2]) / (cost[3] / runs[3]), ep, em, et, es, w, a[2], runs[2] }' \
        "$3" "$4" "$5"
}
{
    printf 'knob\tsetting\tcost\tphi_shift\tmu_shift\tln_median_tc_shift\tsd_ln_tc_shift\tworst\tarrested\n'
    for dt in 0.01 0.02 0.03 0.04 0.06 0.08; do
        cand=${d}_dt${dt}.tsv
        [ -f "$cand" ] || cand=${d}_dt${dt}_newkernel.tsv
        shift_row dt "$dt" "${d}_dt0.005.tsv" "$cand" "${d}_dt0.02_newkernel.tsv"
    done
    for n in 250 500 2000; do
        shift_row N "$n" "${d}_threshold1e-7.tsv" "${d}_n$n.tsv" "${d}_threshold1e-7.tsv"
    done
    for t in 1e-7 2e-7 4e-7; do
        shift_row threshold "$t" "${d}_threshold7e-8.tsv" "${d}_threshold$t.tsv" "${d}_threshold1e-7.tsv"
    done
    for s in first 25 50 100; do
        shift_row sustain "$s" "${d}_sustain200.tsv" "${d}_sustain$s.tsv" "${d}_sustain100.tsv"
    done
} > "$out/pareto_knobs.tsv"
bash "$root/bench/replicas_resamples.sh" | awk '/^# resamples/ { exit } !/^#/' > "$out/pareto_replicas.tsv"
gnuplot <<GP
set terminal pngcairo size 1100,460 font ",10"
set output "$figure.png"
set multiplot layout 1,2
set datafile separator "\t"
set key top right
set logscale x
set grid
set title "every knob against its reference (mu_s = 1, N = 1000, ratio 0.3)"
set xlabel "particle-steps per run, relative to the default"
set ylabel "largest shift / reference 95% half-width"
set xrange [0.1:5]
set yrange [0:5]
sel(k) = strcol(1) eq k ? \$3 : NaN
plot 1 w l dt 2 lc "gray" t "statistical 95% half-width", \
     "$out/pareto_knobs.tsv" u 3:8:(strcol(2)) skip 1 w labels offset 0,0.8 font ",8" notitle, \
     "" u (sel("dt")):8 skip 1 w p pt 7 ps 1.3 t "time step", \
     "" u (sel("N")):8 skip 1 w p pt 5 ps 1.3 t "N", \
     "" u (sel("threshold")):8 skip 1 w p pt 9 ps 1.5 t "arrest threshold", \
     "" u (sel("sustain")):8 skip 1 w p pt 11 ps 1.5 t "sustain time (first = first crossing)"
set title "replicas per ratio (mu_s = 1, N = 1000, 11 ratios)"
set xlabel "particle-steps"
set ylabel "95% half-width of mu_c"
set key top right
set xrange [1e10:2e11]
set yrange [0:0.08]
plot 0.03 w l dt 2 lc "gray" t "issue 10 target 0.03", \
     "$out/pareto_replicas.tsv" u 3:6:(sprintf("%s seeds", stringcolumn(1))) skip 1 w labels offset 0,1 notitle, \
     "" u 3:6 skip 1 w lp pt 7 ps 1.5 t "censored log-normal fit"
unset multiplot
GP
echo "wrote $out/pareto_knobs.tsv, $out/pareto_replicas.tsv, $figure.png"
