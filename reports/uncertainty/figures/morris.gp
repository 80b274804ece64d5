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
set xrange [9.9999999999999995e-08:100]
set logscale x
set xtics mirror
set format x '%g'
set xlabel 'mu*'
set key
set label 'geometry.conformity_screw' at first 0.32323064350496972, first 0.38507802751333503 right offset character -0.6, 0.0 noenhanced front
set label 'geometry.conformity_nut' at first 0.34923579338376681, first 0.35059221246422334 left offset character 0.6, 0.0 noenhanced front
set label 'geometry.return_tube_angle' at first 0.45955415790178317, first 0.57017434974401848 left offset character 0.6, 1.0 noenhanced front
set label 'inertia.motor_inertia' at first 1.2699856735826077e-07, first 3.2626145819831107e-07 left offset character 0.6, 0.0 noenhanced front
set label 'stiffness.bearing' at first 1.2026125553316059e-07, first 2.4460067451754567e-07 left offset character 0.6, -1.0 noenhanced front
set label 'stiffness.coupling' at first 1.0058469992538232e-07, first 2.0118370345508536e-07 left offset character 0.6, 2.0 noenhanced front
set label 'stiffness.damping_ratio' at first 0.002843871569826057, first 0.0026487011328900616 left offset character 0.6, 0.0 noenhanced front
set label 'material.youngs_modulus' at first 0.11037240937431567, first 0.11742184018741429 left offset character 0.6, 0.0 noenhanced front
set label 'material.poisson_ratio' at first 0.052694829018900727, first 0.054334660551432636 left offset character 0.6, 0.0 noenhanced front
set label 'material.ball_density' at first 4.0885316943731906e-05, first 2.9292128206922929e-05 left offset character 0.6, 0.0 noenhanced front
set label 'spall.position' at first 2.1629262345468874, first 2.3222605709498141 left offset character 0.6, 0.0 noenhanced front
set label 'spall.depth' at first 8.6041895224150888, first 5.2388023592644579 left offset character 0.6, 0.0 noenhanced front
set label 'spall.impact_time' at first 6.8049426971641608e-05, first 8.9291866739129385e-05 left offset character 0.6, 0.0 noenhanced front
plot emaref_data index 0 using 1:2 with points pt 7 ps 0.5 notitle
unset output
