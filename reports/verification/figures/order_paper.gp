# order_paper.gp - gnuplot script of figure 'Order of accuracy, paper case (dashed: formal order)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot order_paper.gp
# in this directory; it reads order_paper.dat and writes order_paper.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto order_paper.svg when complete.)

set terminal svg size 800,300 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'order_paper.svg' }
if (!exists("emaref_data")) emaref_data = 'order_paper.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Order of accuracy, paper case (dashed: formal order)'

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
set linetype 6 lc rgb '#9400d3' dashtype 2 lw 1 pointtype -1
set label 'slope 5' at first 3.1458386337386137e-05, first 5.5883481526346082e-10 right offset character 0, 0.8 textcolor rgb '#9400d3' front
set linetype 7 lc rgb '#009e73' dashtype 2 lw 1 pointtype -1
set label 'slope 5' at first 6.2916772674772274e-05, first 9.5973334384380047e-09 right offset character 0, 0.8 textcolor rgb '#009e73' front
set linetype 8 lc rgb '#56b4e9' dashtype 2 lw 1 pointtype -1
set label 'slope 6' at first 0.00012583354534954455, first 3.2088517432461614e-07 right offset character 0, 0.8 textcolor rgb '#56b4e9' front
set linetype 9 lc rgb '#e69f00' dashtype 2 lw 1 pointtype -1
set label 'slope 8' at first 0.0002516670906990891, first 1.6966121603984681e-08 right offset character 0, 0.8 textcolor rgb '#e69f00' front
set linetype 10 lc rgb '#f0e442' dashtype 2 lw 1 pointtype -1
set label 'slope 5' at first 4.8397517442132522e-05, first 18513.167304514482 right offset character 0, 0.8 textcolor rgb '#f0e442' front
set key outside right top
plot emaref_data index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45 (event-free)', \
     emaref_data index 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'radau5 (event-free)', \
     emaref_data index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'mpfr-gbs k=3 (event-free)', \
     emaref_data index 3 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'dop853 (event-free)', \
     emaref_data index 4 using 1:2 with linespoints pt 7 ps 0.5 lw 1.2 title 'rk45-fixed (across events)', \
     emaref_data index 5 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 6 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 7 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 8 using 1:2 with lines lw 1.2 notitle, \
     emaref_data index 9 using 1:2 with lines lw 1.2 notitle
unset output
