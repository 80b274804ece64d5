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
set label 'geometry.conformity_screw' at first 0.32323043348980429, first 0.3850778826418258 right offset character -0.6, 0.0 noenhanced front
set label 'geometry.conformity_nut' at first 0.34923571499900319, first 0.3505921424688922 left offset character 0.6, 0.0 noenhanced front
set label 'geometry.return_tube_angle' at first 0.45955436772023256, first 0.57017438143487209 left offset character 0.6, 1.0 noenhanced front
set label 'inertia.motor_inertia' at first 6.0810706189740053e-07, first 1.810131234734564e-06 left offset character 0.6, 0.0 noenhanced front
set label 'stiffness.bearing' at first 1.80953342861917e-07, first 2.6516063735024247e-07 left offset character 0.6, 1.0 noenhanced front
set label 'stiffness.coupling' at first 1.8589588310774506e-07, first 2.9118219321776106e-07 left offset character 0.6, -1.0 noenhanced front
set label 'stiffness.damping_ratio' at first 0.0028439954854064986, first 0.0026485659033372863 left offset character 0.6, 0.0 noenhanced front
set label 'material.youngs_modulus' at first 0.1103724928362864, first 0.11742176117067109 left offset character 0.6, 0.0 noenhanced front
set label 'material.poisson_ratio' at first 0.052694991457883547, first 0.05433472522349693 left offset character 0.6, 0.0 noenhanced front
set label 'material.ball_density' at first 4.0824163499562915e-05, first 2.9243064514855624e-05 left offset character 0.6, 0.0 noenhanced front
set label 'spall.position' at first 2.1629263751092691, first 2.3222607258947621 left offset character 0.6, 0.0 noenhanced front
set label 'spall.depth' at first 8.6041893451377245, first 5.2388025082300524 left offset character 0.6, 0.0 noenhanced front
set label 'spall.impact_time' at first 6.7625165043120464e-05, first 8.8846779743842813e-05 left offset character 0.6, 0.0 noenhanced front
plot emaref_data index 0 using 1:2 with points pt 7 ps 0.5 notitle
unset output
