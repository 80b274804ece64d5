# fc.gp - gnuplot script of figure 'Fault characteristic FC (Eq. 34), one panel per channel (each its own scale)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot fc.gp
# in this directory; it reads fc.dat and writes fc.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto fc.svg when complete.)

set terminal svg size 900,1700 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'fc.svg' }
if (!exists("emaref_data")) emaref_data = 'fc.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set multiplot layout 8,1 margins 0.10,0.97,0.035,0.976 spacing 0,0.03 title 'Fault characteristic FC (Eq. 34), one panel per channel (each its own scale)'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'paper' at first 25, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set key
set label 1 'x\_s' at graph 0.01, graph 0.92
plot emaref_data index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle

# ---- panel 1
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'x\_n' at graph 0.02, graph 0.88 left front
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
unset key
plot emaref_data index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle

# ---- panel 2
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'y\_s' at graph 0.02, graph 0.88 left front
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
unset key
plot emaref_data index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle

# ---- panel 3
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'y\_n' at graph 0.02, graph 0.88 left front
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
unset key
plot emaref_data index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle

# ---- panel 4
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'z\_s' at graph 0.02, graph 0.88 left front
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
unset key
plot emaref_data index 4 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle

# ---- panel 5
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'z\_n' at graph 0.02, graph 0.88 left front
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
unset key
plot emaref_data index 5 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle

# ---- panel 6
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'theta\_s' at graph 0.02, graph 0.88 left front
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
unset key
plot emaref_data index 6 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle

# ---- panel 7
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'theta\_m' at graph 0.02, graph 0.88 left front
set ylabel 'FC'
set xrange [10:200]
set xtics mirror
set format x '%g'
set xlabel 'operation.preload (N)'
set arrow from first 25, graph 0 to first 25, graph 1 nohead dashtype 2 lc rgb '#808080' back
unset key
plot emaref_data index 7 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 notitle
unset multiplot
unset output
