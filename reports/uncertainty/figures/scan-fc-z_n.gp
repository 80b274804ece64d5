# scan-fc-z_n.gp - gnuplot script of figure 'FC z n over the spall position, return tube at 0.8 pi (pattern regions: bars on the zero line)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot scan-fc-z_n.gp
# in this directory; it reads scan-fc-z_n.dat and writes scan-fc-z_n.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto scan-fc-z_n.svg when complete.)

set terminal svg size 900,450 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'scan-fc-z_n.svg' }
if (!exists("emaref_data")) emaref_data = 'scan-fc-z_n.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'FC z n over the spall position, return tube at 0.8 pi (pattern regions: bars on the zero line)'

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
     emaref_data index 4 using 1:2 with lines lw 1.2 title 'k_f = 4'
unset output
