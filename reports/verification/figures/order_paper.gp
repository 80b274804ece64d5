# order_paper.gp - gnuplot script of figure 'Order of accuracy, paper case', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot order_paper.gp
# in this directory; it reads order_paper.dat and writes order_paper.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto order_paper.svg when complete.)

set terminal svg size 800,300 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'order_paper.svg' }
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Order of accuracy, paper case'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'scaled difference of successive solutions'
set logscale y
set xrange [9.8307457304331678e-07:0.0002516670906990891]
set logscale x
set xtics mirror
set format x '%g'
set xlabel 'h (s)'
set key
plot 'order_paper.dat' index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45 (event-free)', \
     'order_paper.dat' index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'radau5 (event-free)', \
     'order_paper.dat' index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'mpfr-gbs k=3 (event-free)', \
     'order_paper.dat' index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'dop853 (event-free)', \
     'order_paper.dat' index 4 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45-fixed (across events)'
unset output
