#!/usr/bin/env bash
# Fig. 4: (a) mean t_c against mu with 95% BCa intervals and the fitted power laws
# tbar = t0 + A (mu_c - mu)^-alpha; (b) Delta = std/mean against mu. Usage: fig4.sh OUT.
set -euo pipefail
out="$1"
# Fitted curves, one per friction, from powerlaw.tsv's columns by name.
curves=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    $c["status"] == "ok" { printf "(x < %s ? %s + %s*(%s - x)**(-%s) : 1/0) with lines dt 2 lw 2 notitle,",
        $c["mu_c"], $c["t0"], $c["A"], $c["mu_c"], $c["alpha"] }' "$out/powerlaw.tsv")
for kind in png pdf; do
    if [ "$kind" = png ]; then term='pngcairo size 1000,420 font ",11"'; else term='pdfcairo size 10in,4.2in font ",11"'; fi
    gnuplot <<GP
set terminal $term
set output "$out/fig4.$kind"
set datafile commentschars "#"
set datafile missing "NA"
set datafile separator "\t"
set multiplot layout 1,2
set xlabel "mu"
set logscale y
set ylabel "mean t_c / sqrt(m/k_n)"
set title "(a) mean arrest time"
set key top left
plot "$out/ensemble.tsv" using 3:8:9:10 every ::1 with yerrorbars pt 7 title "tbar (95% BCa)", ${curves%,}
unset logscale y
set ylabel "Delta = std / mean"
set title "(b) relative spread"
plot "$out/ensemble.tsv" using 3:11:12:13 every ::1 with yerrorbars pt 7 title "Delta (95% BCa)"
unset multiplot
GP
done
