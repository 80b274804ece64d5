# calibration.gp - gnuplot script of figure 'Global calibration: the best FC beside the published ones', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot calibration.gp
# in this directory; it reads calibration.dat and writes calibration.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto calibration.svg when complete.)

set terminal svg size 1000,450 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'calibration.svg' }
if (!exists("emaref_data")) emaref_data = 'calibration.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Global calibration: the best FC beside the published ones'

# ---- panel 0 (bar chart)
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'FC'
unset xlabel
set format x '%g'
set xtics nomirror
set style histogram clustered gap 1
set style fill solid 0.85 border -1
set boxwidth 0.9 relative
set xzeroaxis lt -1
set xtics rotate by -30 noenhanced
plot emaref_data index 0 using 2:xtic(1) with histograms title 'published', \
     emaref_data index 0 using 3 with histograms title 'model, nominal', \
     emaref_data index 0 using 4 with histograms title 'model, calibrated'
set xzeroaxis lt 0
set style fill empty
unset output
