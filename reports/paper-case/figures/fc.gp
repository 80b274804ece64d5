# fc.gp - gnuplot script of figure 'Fault characteristic FC (Eq. 34)', written by emaref
# (validation/output/ema_plot.c).  Self-contained: restyle and rerun with
#     gnuplot fc.gp
# in this directory; it reads fc.dat and writes fc.svg.
# (emaref itself runs it with -e "emaref_output='...'" to write a temporary
# that is renamed onto fc.svg when complete.)

set terminal svg size 900,500 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'fc.svg' }
if (!exists("emaref_data")) emaref_data = 'fc.dat'
set datafile missing 'NaN'
set encoding utf8
set grid lc rgb '#d8d8d8'
set key top right noopaque
set tics nomirror
set border 3
set title 'Fault characteristic FC (Eq. 34)'

# ---- panel 0 (bar chart)
unset arrow
unset label
unset logscale
set autoscale
set style data lines
set ylabel 'FC'
set xlabel 'channel'
set format x '%g'
set xtics nomirror
set style histogram clustered gap 1
set style fill solid 0.85 border -1
set boxwidth 0.9 relative
set xzeroaxis lt -1
set key bottom right opaque box
plot emaref_data index 0 using 2:xtic(1) with histograms title 'model (exact)', \
     emaref_data index 0 using 3 with histograms title 'model (FFT rect.)', \
     emaref_data index 0 using 4 with histograms title 'paper (simulated)', \
     emaref_data index 0 using 5 with histograms title 'rig (Table 2, increase-rate reading)'
set xzeroaxis lt 0
set style fill empty
unset output
