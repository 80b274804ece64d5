# order_toy.gp - gnuplot script of figure 'Order of accuracy, toy problem', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot order_toy.gp
# in this directory; it reads order_toy.dat and writes order_toy.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto order_toy.svg when complete.)

set terminal svg size 800,300 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'order_toy.svg' }
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Order of accuracy, toy problem'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'error'
set logscale y
set xrange [0.0062500000000000003:1]
set logscale x
set xtics mirror
set format x '%g'
set xlabel 'h'
set key
plot 'order_toy.dat' index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45', \
     'order_toy.dat' index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'radau5', \
     'order_toy.dat' index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'mpfr-gbs k=3', \
     'order_toy.dat' index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'dop853'
unset output
