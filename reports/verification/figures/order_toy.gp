# order_toy.gp - gnuplot script of figure 'Order of accuracy, toy problem (dashed: formal order)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot order_toy.gp
# in this directory; it reads order_toy.dat and writes order_toy.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto order_toy.svg when complete.)

set terminal svg size 800,300 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'order_toy.svg' }
if (!exists("emaref_data")) emaref_data = 'order_toy.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Order of accuracy, toy problem (dashed: formal order)'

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
set linetype 5 lc rgb '#9400d3' dashtype 2 lw 1 pointtype -1
set label 'slope 5' at first 0.40000000000000002, first 2.4162232875823975e-05 right offset character 0, 0.8 textcolor rgb '#9400d3' front
set linetype 6 lc rgb '#009e73' dashtype 2 lw 1 pointtype -1
set label 'slope 5' at first 0.20000000000000001, first 4.2340252548456192e-07 right offset character 0, 0.8 textcolor rgb '#009e73' front
set linetype 7 lc rgb '#56b4e9' dashtype 2 lw 1 pointtype -1
set label 'slope 6' at first 1, first 0.0016937255859375 right offset character 0, 0.8 textcolor rgb '#56b4e9' front
set linetype 8 lc rgb '#e69f00' dashtype 2 lw 1 pointtype -1
set label 'slope 8' at first 1, first 1.3154858606867492e-06 right offset character 0, 0.8 textcolor rgb '#e69f00' front
set key outside right top
plot emaref_data index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45', \
     emaref_data index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'radau5', \
     emaref_data index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'mpfr-gbs k=3', \
     emaref_data index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'dop853', \
     emaref_data index 4 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 5 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 6 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 7 using 1:2 with lines lw 1.2 notitle
unset output
