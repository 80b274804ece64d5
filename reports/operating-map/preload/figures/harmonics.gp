# harmonics.gp - gnuplot script of figure 'Exact harmonics P_1..P_3 of the acceleration, normal (lines and points) and faulty (points)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot harmonics.gp
# in this directory; it reads harmonics.dat and writes harmonics.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto harmonics.svg when complete.)

set terminal svg size 900,1700 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'harmonics.svg' }
if (!exists("emaref_data")) emaref_data = 'harmonics.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set multiplot layout 8,1 margins 0.10,0.97,0.035,0.976 spacing 0,0.03 title 'Exact harmonics P_1..P_3 of the acceleration, normal (lines and points) and faulty (points)'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
unset ylabel
set logscale y
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'paper' at first 25, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set key
set label 1 'x\_s' at graph 0.01, graph 0.92
plot emaref_data index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'normal P_1', \
     emaref_data index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'normal P_2', \
     emaref_data index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'normal P_3', \
     emaref_data index 3 using 1:2 with points pt 7 ps 0.5 title 'faulty P_1', \
     emaref_data index 4 using 1:2 with points pt 7 ps 0.5 title 'faulty P_2', \
     emaref_data index 5 using 1:2 with points pt 7 ps 0.5 title 'faulty P_3'

# ---- panel 1
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'x\_n' at graph 0.02, graph 0.88 left front
set ylabel 'm/s^2'
set logscale y
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set key
plot emaref_data index 6 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 7 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 8 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 9 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 10 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 11 using 1:2 with points pt 7 ps 0.5 notitle

# ---- panel 2
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'y\_s' at graph 0.02, graph 0.88 left front
set ylabel 'm/s^2'
set logscale y
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set key
plot emaref_data index 12 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 13 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 14 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 15 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 16 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 17 using 1:2 with points pt 7 ps 0.5 notitle

# ---- panel 3
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'y\_n' at graph 0.02, graph 0.88 left front
set ylabel 'm/s^2'
set logscale y
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set key
plot emaref_data index 18 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 19 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 20 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 21 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 22 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 23 using 1:2 with points pt 7 ps 0.5 notitle

# ---- panel 4
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'z\_s' at graph 0.02, graph 0.88 left front
set ylabel 'm/s^2'
set logscale y
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set key
plot emaref_data index 24 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 25 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 26 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 27 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 28 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 29 using 1:2 with points pt 7 ps 0.5 notitle

# ---- panel 5
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'z\_n' at graph 0.02, graph 0.88 left front
set ylabel 'm/s^2'
set logscale y
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set key
plot emaref_data index 30 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 31 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 32 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 33 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 34 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 35 using 1:2 with points pt 7 ps 0.5 notitle

# ---- panel 6
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'theta\_s' at graph 0.02, graph 0.88 left front
set ylabel 'rad/s^2'
set logscale y
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set key
plot emaref_data index 36 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 37 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 38 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 39 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 40 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 41 using 1:2 with points pt 7 ps 0.5 notitle

# ---- panel 7
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'theta\_m' at graph 0.02, graph 0.88 left front
set ylabel 'rad/s^2'
set logscale y
set xrange [10:200]
set xtics mirror
set format x '%g'
set xlabel 'operation.preload (N)'
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set key
plot emaref_data index 42 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 43 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 44 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle, \
     emaref_data index 45 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 46 using 1:2 with points pt 7 ps 0.5 notitle, \
     emaref_data index 47 using 1:2 with points pt 7 ps 0.5 notitle
unset multiplot
unset output
