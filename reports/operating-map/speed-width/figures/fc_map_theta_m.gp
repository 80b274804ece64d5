# fc_map_theta_m.gp - written by emaref sweep; `gnuplot fc_map_theta_m.gp` redraws fc_map_theta_m.svg
set terminal svg size 800,600 dynamic enhanced font 'sans,11'
if (exists("emaref_output")) { set output emaref_output } else { set output 'fc_map_theta_m.svg' }
set title 'Fault characteristic FC (Eq. 34) of theta\_m'
set xlabel 'operation.speed\_rpm (rpm)'
set ylabel 'spall.width (m)'
set cblabel 'FC'
set view map
set pm3d map corners2color c1
set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')
set cbrange [-1289.5731055925526:1289.5731055925526]
set datafile missing 'NaN'
set key off
set tics out
set label 1 'paper' at 180,0.001,0 front point pt 7 ps 1.5 lc rgb 'black' offset 1,0.5
set xrange [60:600]
set yrange [0.00025000000000000001:0.0025000000000000001]
splot 'fc_map_theta_m.dat' using 1:2:3 with pm3d, \
      'fc_map_theta_m.dat' using 1:2:(0) with points pt 1 ps 0.4 lc rgb '#555555'
