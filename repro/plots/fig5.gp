# Fig. 5: mu_c and phi_c against mu_s (measured, with the PRL's stated values and published
# references; [approx.] = quoted from memory in docs/method.md section 9), and alpha against mu_s.
# Variables: table (tabulate's TSV), out; optional table_t0 (the table of the fit with t0
# within the measured collapse, table_t0.tsv), drawn beside it (shifted left in mu_s).
set datafile commentschars "#"
set datafile missing "NA"
set datafile separator "\t"
has_t0 = exists("table_t0")
t0src = has_t0 ? table_t0 : table
$prl_mu << EOD
1.0	0.35
EOD
$prl_phi << EOD
0.001	0.64
1.0	0.59
EOD
$boyer << EOD
1.0	0.32
1.0	0.585
EOD
$peyneau << EOD
0.0006	0.10
0.0006	0.639
EOD
do for [kind in "png pdf"] {
    if (kind eq "png") { set terminal pngcairo size 1000,420 font ",11"; set output out.".png" }
    else { set terminal pdfcairo size 10in,4.2in font ",11"; set output out.".pdf" }
    set multiplot layout 1,2
    set logscale x; set xrange [5e-4:2]; set xlabel "mu_s"
    set yrange [0:0.8]; set ylabel "mu_c, phi_c"; set key top left font ",9"
    set title "(a) critical stress ratio and density"
    # mu_c with its 95% profile-likelihood interval (columns 13-14; an open upper end to the
    # top), and with +- se where the table has no profile (older tables).
    unset datafile missing   # else a row with an NA anywhere in the columns read is skipped
    plot table using 1:(strcol(2) eq "NA" ? NaN : $2):(strcol(13) eq "NA" ? NaN : $13):(strcol(14) eq "NA" ? 0.8 : $14) every ::1 \
             with yerrorbars pt 7 lc rgb "blue" title "mu_c, 95% profile (this run)", \
         table using 1:((strcol(13) eq "NA" || strcol(13) eq "") && strcol(2) ne "NA" ? $2 : NaN):(strcol(3) eq "NA" ? NaN : $3) every ::1 \
             with yerrorbars pt 7 lc rgb "blue" notitle, \
         t0src using ($1 * 0.89):(has_t0 && strcol(2) ne "NA" ? $2 : NaN):(strcol(13) eq "NA" ? NaN : $13):(strcol(14) eq "NA" ? 0.8 : $14) every ::1 \
             with yerrorbars pt 5 lc rgb "orange" title (has_t0 ? "mu_c, t0 in the measured collapse" : ""), \
         table using 1:4:5 every ::1 with yerrorbars pt 6 lc rgb "red" title "phi_c (this run)", \
         $prl_mu using 1:2 with points pt 9 ps 1.5 lc rgb "blue" title "mu_c = 0.35, PRL", \
         $prl_phi using 1:2 with points pt 8 ps 1.5 lc rgb "red" title "phi_c = 0.64 / 0.59, PRL", \
         $boyer using 1:2 with points pt 2 ps 1.3 lc rgb "black" title "Boyer 2011 (mu_1, phi_m) [approx.]", \
         $peyneau using 1:2 with points pt 1 ps 1.3 lc rgb "gray40" title "Peyneau-Roux 2008, mu_s = 0 [approx.]"
    set yrange [0:5]; set ylabel "alpha"; set title "(b) divergence exponent"; set key top left
    # The profile-likelihood interval (tabulate's alpha_lo/hi, columns 15-16; an open upper
    # end drawn to the top of the plot), and alpha +- se beside it (older tables: only that).
    plot table using 1:(strcol(6) eq "NA" ? NaN : $6):(strcol(15) eq "NA" ? NaN : $15):(strcol(16) eq "NA" ? 20 : $16) every ::1 with yerrorbars pt 7 lc rgb "dark-green" \
             title "alpha, 95% profile (this run)", \
         table using ($1 * 1.12):(strcol(6) eq "NA" ? NaN : $6):(strcol(7) eq "NA" ? NaN : $7) every ::1 with yerrorbars pt 6 lc rgb "gray50" title "alpha +- se", \
         t0src using ($1 * 0.89):(has_t0 && strcol(6) ne "NA" ? $6 : NaN):(strcol(15) eq "NA" ? NaN : $15):(strcol(16) eq "NA" ? 20 : $16) every ::1 with yerrorbars pt 5 lc rgb "orange" \
             title (has_t0 ? "alpha, t0 in the measured collapse (95% profile)" : ""), \
         1 with lines dt 2 lc rgb "black" title "alpha = 1 (PRL, low and high mu_s)"
    unset multiplot
    unset logscale
    set datafile missing "NA"
}
