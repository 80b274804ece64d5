# sobol.gp - gnuplot script of figure 'Sobol indices (intervals in the tables)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot sobol.gp
# in this directory; it reads sobol.dat and writes sobol.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto sobol.svg when complete.)

set terminal svg size 1000,450 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'sobol.svg' }
if (!exists("emaref_data")) emaref_data = 'sobol.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Sobol indices (intervals in the tables)'

# ---- panel 0 (bar chart)
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'index'
unset xlabel
set format x '%g'
set xtics nomirror
set style histogram clustered gap 1
set style fill solid 0.85 border -1
set boxwidth 0.9 relative
set xzeroaxis lt -1
set xtics rotate by -40
plot emaref_data index 0 using 2:xtic(1) with histograms title 'S_1 FC y_n', \
     emaref_data index 0 using 3 with histograms title 'S_T FC y_n', \
     emaref_data index 0 using 4 with histograms title 'S_1 FC theta_m', \
     emaref_data index 0 using 5 with histograms title 'S_T FC theta_m'
set xzeroaxis lt 0
set style fill empty
unset output
