# Fig. 2(a,b): gamma_dot and phi against t for one starting state. Variables: files, out,
# threshold (the scene's arrest threshold, drawn dashed; default 1e-9).
if (!exists("threshold")) threshold = 1e-9
set datafile commentschars "#"
set datafile missing "NA"
do for [kind in "png pdf"] {
    if (kind eq "png") { set terminal pngcairo size 1000,420 font ",11"; set output out.".png" }
    else { set terminal pdfcairo size 10in,4.2in font ",11"; set output out.".pdf" }
    set multiplot layout 1,2
    set logscale x; set logscale y; set xrange [1:*]; set yrange [threshold / 100:*]
    set format y "10^{%L}"
    set xlabel "t / sqrt(m/k_n)"; set ylabel "gamma dot sqrt(m/k_n)"; set key bottom left
    set title "(a) strain rate"
    plot for [f in files] f using 1:($2 > 0 ? $2 : 1/0) every ::1 with lines lw 2 title f[strstrt(f, "/runs/") + 6:strlen(f) - 13], \
         threshold with lines dt 2 lc rgb "black" title sprintf("arrest threshold %g", threshold)
    unset logscale y; set format y "%.2f"; set ylabel "phi"; set title "(b) packing fraction"; set key top left
    plot for [f in files] f using 1:5 every ::1 with lines lw 2 notitle
    unset multiplot
    unset logscale; set yrange [*:*]
}
