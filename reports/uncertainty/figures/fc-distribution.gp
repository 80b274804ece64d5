# fc-distribution.gp - gnuplot script of figure 'FC over the assumed parameters (propagation)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot fc-distribution.gp
# in this directory; it reads fc-distribution.dat and writes fc-distribution.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto fc-distribution.svg when complete.)

set terminal svg size 800,700 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'fc-distribution.svg' }
if (!exists("emaref_data")) emaref_data = 'fc-distribution.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set multiplot layout 3,1 margins 0.10,0.97,0.086,0.943 spacing 0,0.03 title 'FC over the assumed parameters (propagation)'

# ---- panel 0
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'fraction of points'
set xrange [-13.691725559312671:1.2802390183876184]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 1.4072, graph 0 to first 1.4072, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'paper' at first 1.4072, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 1.0647, graph 0 to first 1.0647, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'rig' at first 1.0647, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.11174399999999998, graph 0 to first 0.11174399999999998, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'rig, other reading' at first 0.11174399999999998, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set key
set key top center
plot emaref_data index 0 using 1:2 with boxes title 'FC y\_n'

# ---- panel 1
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'FC y\_s' at graph 0.02, graph 0.88 left front
set ylabel 'fraction'
set xrange [-13.691725559312671:1.2802390183876184]
set xtics mirror
set format x ''
unset xlabel
set arrow from first 0.99490000000000001, graph 0 to first 0.99490000000000001, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'paper' at first 0.99490000000000001, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 0.75754299999999997, graph 0 to first 0.75754299999999997, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'rig' at first 0.75754299999999997, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set arrow from first 1.4721770000000001, graph 0 to first 1.4721770000000001, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'rig, other reading' at first 1.4721770000000001, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set key
set key top center
plot emaref_data index 1 using 1:2 with boxes title 'FC y\_s'

# ---- panel 2
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set label 'FC theta\_m' at graph 0.02, graph 0.88 left front
set ylabel 'fraction'
set xrange [-13.691725559312671:1.2802390183876184]
set xtics mirror
set format x '%g'
set xlabel 'FC'
set arrow from first -0.67520000000000002, graph 0 to first -0.67520000000000002, graph 1 nohead dashtype 2 lc rgb '#808080' back
set label 'paper' at first -0.67520000000000002, graph 0.98 right rotate by 90 offset character -0.4, 0 textcolor rgb '#606060' front
set key
set key top center
plot emaref_data index 2 using 1:2 with boxes title 'FC theta\_m'
unset multiplot
unset output
