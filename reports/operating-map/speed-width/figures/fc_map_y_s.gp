# fc_map_y_s.gp - written by emaref sweep; `gnuplot fc_map_y_s.gp` redraws fc_map_y_s.svg
set terminal svg size 860,620 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'fc_map_y_s.svg' }
if (!exists("emaref_data")) emaref_data = 'fc_map_y_s.dat'
set title 'Fault characteristic FC (Eq. 34) of y\_s (colour saturates beyond |FC| = 71.6; grey: failed point)'
set xlabel 'operation.speed\_rpm (rpm)'
set ylabel 'spall.width (m)'
set cblabel 'FC'
set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')
set cbrange [-71.562138517181594:71.562138517181594]
set datafile missing 'NaN'
set key off
set tics out
set style fill solid 1.0 noborder
set label 1 'paper' at 180,0.001 front point pt 7 ps 1.5 lc rgb 'black' offset 1,0.6
set xrange [45:615]
set yrange [0.000125:0.0026250000000000002]
plot emaref_data index 0 using 1:2:3:4:5:6:7 with boxxyerror fc palette, \
     emaref_data index 1 using 1:2:3:4:5:6 with boxxyerror fc rgb '#aaaaaa', \
     emaref_data index 0 using 1:2 with points pt 1 ps 0.4 lc rgb '#555555'
