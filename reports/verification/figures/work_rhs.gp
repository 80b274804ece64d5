# work_rhs.gp - gnuplot script of figure 'Work-precision: right-hand sides', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot work_rhs.gp
# in this directory; it reads work_rhs.dat and writes work_rhs.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto work_rhs.svg when complete.)

set terminal svg size 800,300 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'work_rhs.svg' }
if (!exists("emaref_data")) emaref_data = 'work_rhs.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Work-precision: right-hand sides'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'max |d|/RMS'
set logscale y
set xrange [1590:150985]
set logscale x
set xtics mirror
set format x '%g'
set xlabel 'rhs evaluations'
set key
plot emaref_data index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45', \
     emaref_data index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'radau5', \
     emaref_data index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'dop853', \
     emaref_data index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'gsl-rk8pd'
unset output
