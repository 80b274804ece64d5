# morris.gp - gnuplot script of figure 'Morris screening of FC y_n (log axes)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot morris.gp
# in this directory; it reads morris.dat and writes morris.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto morris.svg when complete.)

set terminal svg size 900,600 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'morris.svg' }
if (!exists("emaref_data")) emaref_data = 'morris.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Morris screening of FC y_n (log axes)'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'sigma'
set yrange [9.9999999999999995e-08:10]
set logscale y
set xrange [9.9999999999999995e-08:1000]
set logscale x
set xtics mirror
set format x '%g'
set xlabel 'mu*'
set key
set label 'geometry.conformity_screw' at first 0.19938247998959882, first 0.19203090318065141 left offset character 0.6, 0.0 noenhanced front
set label 'geometry.conformity_nut' at first 0.12798800041259339, first 0.11123564967374236 left offset character 0.6, -1.0 noenhanced front
set label 'geometry.return_tube_angle' at first 2.7209402191991554, first 2.5435515494337615 left offset character 0.6, -1.0 noenhanced front
set label 'inertia.motor_inertia' at first 4.4648590603417005e-07, first 9.3117431417270988e-07 left offset character 0.6, -1.0 noenhanced front
set label 'stiffness.bearing' at first 7.1168974392100514e-07, first 1.4400774261900291e-06 left offset character 0.6, 0.0 noenhanced front
set label 'stiffness.coupling' at first 4.3947312562686591e-07, first 9.0430023488679338e-07 left offset character 0.6, 2.0 noenhanced front
set label 'stiffness.damping_ratio' at first 0.0034609879556166479, first 0.0028152388093718992 left offset character 0.6, 0.0 noenhanced front
set label 'material.youngs_modulus' at first 0.08072004975125506, first 0.077086952414794768 right offset character -0.6, 0.0 noenhanced front
set label 'material.poisson_ratio' at first 0.028908424415711342, first 0.031077419501575929 right offset character -0.6, 0.0 noenhanced front
set label 'material.ball_density' at first 9.0478573105009382e-05, first 0.00011152119488133288 right offset character -0.6, 0.0 noenhanced front
set label 'spall.angle' at first 3.3696186215822101, first 3.7724189949418703 left offset character 0.6, 0.0 noenhanced front
set label 'spall.crossing' at first 2.1477536847470589, first 2.891083415367032 right offset character -0.6, 0.0 noenhanced front
set label 'spall.depth' at first 11.394249213912151, first 8.4193779949844156 left offset character 0.6, 0.0 noenhanced front
set label 'spall.impact_time' at first 9.9606297218700777e-05, first 0.00012586906698157285 left offset character 0.6, 0.0 noenhanced front
plot emaref_data index 0 using 1:2 with points pt 7 ps 0.5 notitle
unset output
