# tolerance.gp - gnuplot script of figure 'Tolerance proportionality', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot tolerance.gp
# in this directory; it reads tolerance.dat and writes tolerance.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto tolerance.svg when complete.)

set terminal svg size 800,300 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'tolerance.svg' }
if (!exists("emaref_data")) emaref_data = 'tolerance.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Tolerance proportionality'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'max |d|/RMS (accelerations)'
set logscale y
set xrange [1e-13:0.0001]
set logscale x
set xtics mirror
set format x '%g'
set xlabel 'rtol'
set key
plot emaref_data index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45', \
     emaref_data index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'radau5'
unset output
