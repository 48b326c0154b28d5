#!/usr/bin/env bash
# The PRL's Fig. 2(a,b) at reduced size: one starting state (seed 1) of N = 500 spheres with
# mu_s = 1 (data/scenes/small.ini, the default mixed cell) under four applied shear stresses,
# gamma_dot(t) and phi(t).
# Runs continue 3000 tau0 past t_c (--hold-time) to show the creep after arrest.
# Writes docs/figures/fig2_reduced.png and the runs' TSV records to stdout. About 3 minutes.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
taus="1e-5 2.5e-5 3.5e-5 5e-5"   # tau_a/p_a = 0.1, 0.25, 0.35, 0.5 (Cauchy ratios)
pids=()
for tau in $taus; do
    "$bin/simulate" --scene "$root/data/scenes/small.ini" --mu-s 1 --tau "$tau" --t-max 1e4 \
        --hold-time 3000 --seed 1 --timeseries "$work/tau_$tau.tsv" > "$work/rec_$tau.tsv" &
    pids+=($!)
done
for pid in "${pids[@]}"; do
    wait "$pid" || { echo "fig2.sh: a run failed; no figure written" >&2; exit 1; }
done
cat "$work"/rec_*.tsv
plot_rate="" plot_phi=""
for tau in $taus; do
    plot_rate+="'$work/tau_$tau.tsv' using 1:(\$2>0?\$2:1/0) with lines lw 2 title 'tau_a = $tau',"
    plot_phi+="'$work/tau_$tau.tsv' using 1:5 with lines lw 2 title 'tau_a = $tau',"
done
gnuplot <<GP
set terminal pngcairo size 1000,420 font ",11"
set output "$root/docs/figures/fig2_reduced.png"
set datafile commentschars "#"
set key autotitle columnhead
set multiplot layout 1,2
set logscale xy
set xrange [1:1e4]
set yrange [1e-11:1e-2]
set format y "10^{%L}"
set xlabel "t / sqrt(m/k_n)"
set ylabel "gamma dot  sqrt(m/k_n)"
set title "(a) strain rate, N = 500, mu_s = 1"
set key bottom left
plot ${plot_rate%,}, 1e-7 with lines dt 2 lc rgb "black" title "arrest threshold 1e-7 (small.ini)", \
     1e-9 with lines dt 3 lc rgb "gray40" title "PRL 1e-9"
unset logscale y
set yrange [0:0.65]
set format y "%.1f"
set ylabel "phi"
set title "(b) packing fraction"
set key top left
plot ${plot_phi%,}
unset multiplot
GP
echo "wrote $root/docs/figures/fig2_reduced.png" >&2
