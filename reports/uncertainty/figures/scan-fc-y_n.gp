# scan-fc-y_n.gp - gnuplot script of figure 'FC y n over the spall position, return tube at 0.8 pi (pattern regions: bars on the zero line)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot scan-fc-y_n.gp
# in this directory; it reads scan-fc-y_n.dat and writes scan-fc-y_n.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto scan-fc-y_n.svg when complete.)

set terminal svg size 900,450 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'scan-fc-y_n.svg' }
if (!exists("emaref_data")) emaref_data = 'scan-fc-y_n.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'FC y n over the spall position, return tube at 0.8 pi (pattern regions: bars on the zero line)'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'FC'
set xrange [-179.95816881947667:179.91683118052353]
set xtics mirror
set format x '%g'
set xlabel 'phi_f (deg, from +y)'
set key
set key outside right
plot emaref_data index 0 using 1:2 with lines lw 1.2 title 'k_f = 0', \
     emaref_data index 1 using 1:2 with lines lw 1.2 title 'k_f = 1', \
     emaref_data index 2 using 1:2 with lines lw 1.2 title 'k_f = 2', \
     emaref_data index 3 using 1:2 with lines lw 1.2 title 'k_f = 3', \
     emaref_data index 4 using 1:2 with lines lw 1.2 title 'k_f = 4', \
     emaref_data index 5 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 6 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 7 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 8 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 9 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 10 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 11 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 12 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 13 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 14 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 15 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 16 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 17 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 18 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 19 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 20 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 21 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 22 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 23 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 24 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 25 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 26 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 27 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 28 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 29 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 30 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 31 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 32 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 33 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 34 using 1:2 with lines lw 1.2 notitle
unset output
