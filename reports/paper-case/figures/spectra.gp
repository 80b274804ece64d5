# spectra.gp - gnuplot script of figure 'Acceleration spectra, normal and faulty (rectangular window; drawn decimated: each of 200 frequency buckets by its smallest and largest bin)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot spectra.gp
# in this directory; it reads spectra.dat and writes spectra.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto spectra.svg when complete.)

set terminal svg size 900,1100 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'spectra.svg' }
if (!exists("emaref_data")) emaref_data = 'spectra.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set multiplot layout 5,1 margins 0.10,0.97,0.055,0.964 spacing 0,0.03 title 'Acceleration spectra, normal and faulty (rectangular window; drawn decimated: each of 200 frequency buckets by its smallest and largest bin)'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'y_n (m/s^2)'
set logscale y
set xrange [0:161.42356907750846]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 40.355892269377115, graph 0 to first 40.355892269377115, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'f_b' at first 40.355892269377115, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 80.71178453875423, graph 0 to first 80.71178453875423, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '2f_b' at first 80.71178453875423, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 121.06767680813135, graph 0 to first 121.06767680813135, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '3f_b' at first 121.06767680813135, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set key
set format y '10^{%L}'
set lmargin 14
plot emaref_data index 0 using 1:2 with lines lw 1.2 title 'normal', \
     emaref_data index 1 using 1:2 with lines lw 1.2 title 'faulty'

# ---- panel 1
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'y_s (m/s^2)'
set logscale y
set xrange [0:161.42356907750846]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 40.355892269377115, graph 0 to first 40.355892269377115, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'f_b' at first 40.355892269377115, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 80.71178453875423, graph 0 to first 80.71178453875423, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '2f_b' at first 80.71178453875423, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 121.06767680813135, graph 0 to first 121.06767680813135, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '3f_b' at first 121.06767680813135, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
unset key
set format y '10^{%L}'
set lmargin 14
plot emaref_data index 2 using 1:2 with lines lw 1.2 title 'normal', \
     emaref_data index 3 using 1:2 with lines lw 1.2 title 'faulty'

# ---- panel 2
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'z_n (m/s^2)'
set logscale y
set xrange [0:161.42356907750846]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 40.355892269377115, graph 0 to first 40.355892269377115, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'f_b' at first 40.355892269377115, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 80.71178453875423, graph 0 to first 80.71178453875423, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '2f_b' at first 80.71178453875423, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 121.06767680813135, graph 0 to first 121.06767680813135, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '3f_b' at first 121.06767680813135, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
unset key
set format y '10^{%L}'
set lmargin 14
plot emaref_data index 4 using 1:2 with lines lw 1.2 title 'normal', \
     emaref_data index 5 using 1:2 with lines lw 1.2 title 'faulty'

# ---- panel 3
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'z_s (m/s^2)'
set logscale y
set xrange [0:161.42356907750846]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 40.355892269377115, graph 0 to first 40.355892269377115, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'f_b' at first 40.355892269377115, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 80.71178453875423, graph 0 to first 80.71178453875423, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '2f_b' at first 80.71178453875423, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 121.06767680813135, graph 0 to first 121.06767680813135, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '3f_b' at first 121.06767680813135, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
unset key
set format y '10^{%L}'
set lmargin 14
plot emaref_data index 6 using 1:2 with lines lw 1.2 title 'normal', \
     emaref_data index 7 using 1:2 with lines lw 1.2 title 'faulty'

# ---- panel 4
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'theta_m (rad/s^2)'
set logscale y
set xrange [0:161.42356907750846]
set xtics mirror
set format x '%g'
set xlabel 'frequency (Hz)'
set arrow from first 40.355892269377115, graph 0 to first 40.355892269377115, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'f_b' at first 40.355892269377115, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 80.71178453875423, graph 0 to first 80.71178453875423, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '2f_b' at first 80.71178453875423, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 121.06767680813135, graph 0 to first 121.06767680813135, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label '3f_b' at first 121.06767680813135, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
unset key
set format y '10^{%L}'
set lmargin 14
plot emaref_data index 8 using 1:2 with lines lw 1.2 title 'normal', \
     emaref_data index 9 using 1:2 with lines lw 1.2 title 'faulty'
unset multiplot
unset output
