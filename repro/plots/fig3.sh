#!/usr/bin/env bash
# Fig. 3: Kaplan-Meier survival C(t_c) per (mu_s, tau_a) group, with the fitted log-normal
# 1 - Phi((ln t - m)/s). Usage: fig3.sh BIN OUT (reads OUT/runs.tsv and OUT/ensemble.tsv).
set -euo pipefail
bin="$1" out="$2"
dir="$out/fig3"
mkdir -p "$dir"
rm -f "$dir"/*.tsv
# One sample file per group: t (t_c, or t_max for censored runs) and arrested.
awk -F'\t' -v dir="$dir" 'NR > 1 { f = dir "/group_" $1 "_" $2 ".sample"; if (!(f in seen)) { print "t\tarrested" > f; seen[f] = 1 }
    print (($6 == 1) ? $7 : $8) "\t" $6 > f }' "$out/runs.tsv"
plots=""
fits=""
k=0
for sample in "$dir"/group_*.sample; do
    name="$(basename "$sample" .sample)"
    k=$((k + 1))
    if "$bin/postprocess" survival --out "$dir/$name.tsv" "$sample" 2>/dev/null; then
        label="${name#group_}"
        plots+="'$dir/$name.tsv' using 1:4 every ::1 with steps lw 2 lc $k title 'mu_s, tau_a = ${label/_/, }' noenhanced,"
    fi
done
# Log-normal fits from the ensemble rows (m in column 6, s in 7).
fits=$(awk -F'\t' 'NR > 2 && $6 != "NA" { printf "0.5*erfc((log(x)-%s)/(%s*sqrt(2))) with lines dt 2 lc %d notitle,", $6, $7, NR - 2 }' "$out/ensemble.tsv")
all="${plots}${fits}"
if [ -z "$all" ]; then all="NaN notitle"; fi
for kind in png pdf; do
    if [ "$kind" = png ]; then term='pngcairo size 700,500 font ",11"'; else term='pdfcairo size 7in,5in font ",11"'; fi
    gnuplot <<GP
set terminal $term
set output "$out/fig3.$kind"
set datafile commentschars "#"
set logscale x
set xlabel "t_c / sqrt(m/k_n)"
set ylabel "C(t_c)"
set yrange [0:1.05]
set key outside right font ",8"
set title "survival of arrest times (steps: Kaplan-Meier; dashed: log-normal fits)"
plot ${all%,}
GP
done
