# fc.gp - gnuplot script of figure 'Fault characteristic FC (Eq. 34) of every channel', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot fc.gp
# in this directory; it reads fc.dat and writes fc.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto fc.svg when complete.)

set terminal svg size 900,450 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'fc.svg' }
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Fault characteristic FC (Eq. 34) of every channel'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x '%g'
set xlabel 'operation.preload (N)'
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'paper' at first 25, graph 0.98 right rotate by 90 offset character -0.4, 0 font ',9' textcolor rgb '#606060' front
set key
plot 'fc.dat' index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'x\_s', \
     'fc.dat' index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'x\_n', \
     'fc.dat' index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'y\_s', \
     'fc.dat' index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'y\_n', \
     'fc.dat' index 4 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'z\_s', \
     'fc.dat' index 5 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'z\_n', \
     'fc.dat' index 6 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'theta\_s', \
     'fc.dat' index 7 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'theta\_m'
unset output
