# morris.gp - gnuplot script of figure 'Morris screening of FC y_n', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot morris.gp
# in this directory; it reads morris.dat and writes morris.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto morris.svg when complete.)

set terminal svg size 800,500 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'morris.svg' }
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Morris screening of FC y_n'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'sigma'
set xrange [0:2.7087815827076982]
set xtics mirror
set format x '%g'
set xlabel 'mu*'
set key
set key outside right
plot 'morris.dat' index 0 using 1:2 with points pt 7 ps 0.5 title 'geometry.conformity-screw', \
     'morris.dat' index 1 using 1:2 with points pt 7 ps 0.5 title 'geometry.conformity-nut', \
     'morris.dat' index 2 using 1:2 with points pt 7 ps 0.5 title 'geometry.return-tube-angle', \
     'morris.dat' index 3 using 1:2 with points pt 7 ps 0.5 title 'inertia.motor-inertia', \
     'morris.dat' index 4 using 1:2 with points pt 7 ps 0.5 title 'stiffness.bearing', \
     'morris.dat' index 5 using 1:2 with points pt 7 ps 0.5 title 'stiffness.coupling', \
     'morris.dat' index 6 using 1:2 with points pt 7 ps 0.5 title 'stiffness.damping-ratio', \
     'morris.dat' index 7 using 1:2 with points pt 7 ps 0.5 title 'material.youngs-modulus', \
     'morris.dat' index 8 using 1:2 with points pt 7 ps 0.5 title 'material.poisson-ratio', \
     'morris.dat' index 9 using 1:2 with points pt 7 ps 0.5 title 'material.ball-density', \
     'morris.dat' index 10 using 1:2 with points pt 7 ps 0.5 title 'spall.angle', \
     'morris.dat' index 11 using 1:2 with points pt 7 ps 0.5 title 'spall.crossing', \
     'morris.dat' index 12 using 1:2 with points pt 7 ps 0.5 title 'spall.depth', \
     'morris.dat' index 13 using 1:2 with points pt 7 ps 0.5 title 'spall.impact-time'
unset output
