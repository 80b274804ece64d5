# work_time.gp - gnuplot script of figure 'Work-precision: wall time', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot work_time.gp
# in this directory; it reads work_time.dat and writes work_time.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto work_time.svg when complete.)

set terminal svg size 800,300 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'work_time.svg' }
if (!exists("emaref_data")) emaref_data = 'work_time.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Work-precision: wall time'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'max |d|/RMS'
set logscale y
set xrange [0.0023686019994784147:0.18947491899962188]
set logscale x
set xtics mirror
set format x '%g'
set xlabel 'wall time (s)'
set key
plot emaref_data index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45', \
     emaref_data index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'radau5', \
     emaref_data index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'dop853', \
     emaref_data index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'gsl-rk8pd'
unset output
