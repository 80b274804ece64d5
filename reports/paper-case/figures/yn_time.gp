# yn_time.gp - gnuplot script of figure 'y_n acceleration over three ball-passage periods (each panel on its own scale)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot yn_time.gp
# in this directory; it reads yn_time.dat and writes yn_time.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto yn_time.svg when complete.)

set terminal svg size 900,650 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'yn_time.svg' }
if (!exists("emaref_data")) emaref_data = 'yn_time.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set multiplot layout 2,1 margins 0.10,0.97,0.092,0.938 spacing 0,0.03 title 'y_n acceleration over three ball-passage periods (each panel on its own scale)'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'normal: a_{y_n} (m/s^2)'
set xrange [0.5:0.57433858679111549]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 0.51386201542155419, graph 0 to first 0.51386201542155419, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'out' at first 0.51386201542155419, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.52037010753780888, graph 0 to first 0.52037010753780888, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'in' at first 0.52037010753780888, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.53864154435192602, graph 0 to first 0.53864154435192602, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'out' at first 0.53864154435192602, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.54514963646818082, graph 0 to first 0.54514963646818082, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'in' at first 0.54514963646818082, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.56342107328229796, graph 0 to first 0.56342107328229796, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'out' at first 0.56342107328229796, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.56992916539855265, graph 0 to first 0.56992916539855265, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'in' at first 0.56992916539855265, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set key
set offsets 0, 0, graph 0.3, 0
plot emaref_data index 0 using 1:2 with lines lw 1.2 notitle

# ---- panel 1
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'faulty: a_{y_n} (m/s^2)'
set xrange [0.5:0.57433858679111549]
set xtics mirror
set format x '%g'
set xlabel 't (s)'
set arrow from first 0.50082400899396473, graph 0 to first 0.50082400899396473, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'spall in' at first 0.50082400899396473, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.50472629701449567, graph 0 to first 0.50472629701449567, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'impact' at first 0.50472629701449567, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.50862858503502661, graph 0 to first 0.50862858503502661, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'spall out' at first 0.50862858503502661, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.51386201542155419, graph 0 to first 0.51386201542155419, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'out' at first 0.51386201542155419, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.52037010753780888, graph 0 to first 0.52037010753780888, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'in' at first 0.52037010753780888, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.52560353792433656, graph 0 to first 0.52560353792433656, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'spall in' at first 0.52560353792433656, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.5295058259448675, graph 0 to first 0.5295058259448675, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'impact' at first 0.5295058259448675, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.53340811396539833, graph 0 to first 0.53340811396539833, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'spall out' at first 0.53340811396539833, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.53864154435192602, graph 0 to first 0.53864154435192602, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'out' at first 0.53864154435192602, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.54514963646818082, graph 0 to first 0.54514963646818082, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'in' at first 0.54514963646818082, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.5503830668547085, graph 0 to first 0.5503830668547085, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'spall in' at first 0.5503830668547085, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.55428535487523933, graph 0 to first 0.55428535487523933, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'impact' at first 0.55428535487523933, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.55818764289577028, graph 0 to first 0.55818764289577028, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'spall out' at first 0.55818764289577028, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.56342107328229796, graph 0 to first 0.56342107328229796, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'out' at first 0.56342107328229796, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.56992916539855265, graph 0 to first 0.56992916539855265, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'in' at first 0.56992916539855265, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
unset key
set offsets 0, 0, graph 0.3, 0
plot emaref_data index 1 using 1:2 with lines lw 1.2 notitle
unset multiplot
unset output
