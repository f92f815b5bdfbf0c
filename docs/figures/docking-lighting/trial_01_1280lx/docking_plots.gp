# Written by vdock (docking_plots.cc); run with: gnuplot docking_plots.gp
set datafile missing NaN
set terminal pngcairo size 1000,1400 font 'Sans,10'
set output 'docking_time_series.png'
set arrow 1 from 1.335, graph 0 to 1.335, graph 1 nohead dt 2 lc rgb '#808080'
set arrow 2 from 2.1675, graph 0 to 2.1675, graph 1 nohead dt 2 lc rgb '#808080'
set arrow 3 from 12.3, graph 0 to 12.3, graph 1 nohead dt 2 lc rgb '#808080'
set multiplot layout 5,1 title "Docking run: pool_40ftu_1280lx.json [trial 1, 1280 lx]  (40 FTU)" noenhanced
set grid
set xrange [0:12.3]
set key outside right top
set lmargin 12
set rmargin 22
set label 1 "VisualServoing" at 1.335, graph 1.03 rotate by 15 font 'Sans,8'
set label 2 "DockingApproach" at 2.1675, graph 1.1 rotate by 15 font 'Sans,8'
set label 3 "Docked" at 12.3, graph 1.17 rotate by 15 font 'Sans,8'
set tmargin 4
set ylabel 'fitness F'
set yrange [0:1.4]
plot 'docking_plot.dat' u 1:2 w l lw 1.5 lc rgb '#1f77b4' t 'F (RM-GA)', 0.4 w l dt 3 lc rgb '#d62728' t 'detect threshold'
unset label
set tmargin 1
set autoscale y
set ylabel 'x (depth) [mm]'
plot 'docking_plot.dat' u 1:3 w l lw 1.5 lc rgb 'black' t 'true', '' u 1:7 w l lc rgb '#d62728' t 'estimated', '' u 1:11 w l dt 2 lc rgb '#2ca02c' t 'desired x_d'
set ylabel 'y (horizontal) [mm]'
plot 'docking_plot.dat' u 1:4 w l lw 1.5 lc rgb 'black' t 'true', '' u 1:8 w l lc rgb '#d62728' t 'estimated', 15 w l dt 2 lc rgb '#2ca02c' t 'set-point'
set ylabel 'z (vertical) [mm]'
plot 'docking_plot.dat' u 1:5 w l lw 1.5 lc rgb 'black' t 'true', '' u 1:9 w l lc rgb '#d62728' t 'estimated', -20 w l dt 2 lc rgb '#2ca02c' t 'set-point'
set ylabel 'yaw [deg]'
set xlabel 'time [s]'
plot 'docking_plot.dat' u 1:6 w l lw 1.5 lc rgb 'black' t 'true', '' u 1:10 w l lc rgb '#d62728' t 'estimated', 0 w l dt 2 lc rgb '#2ca02c' t 'set-point'
unset multiplot
reset
set datafile missing NaN
set terminal pngcairo size 1000,800 font 'Sans,10'
set output 'docking_trajectory_3d.png'
set title 'Vehicle path (world frame; height = -z)'
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set zlabel 'height -z [mm]' rotate parallel
set grid
set view 62, 35
set ticslevel 0
set key top left
splot 'docking_plot.dat' u 12:13:(-$14) w l lw 2 lc rgb '#1f77b4' t 'vehicle origin', '' every ::0::0 u 12:13:(-$14) w p pt 7 ps 1.5 lc rgb '#2ca02c' t 'start', '' every ::369::369 u 12:13:(-$14) w p pt 9 ps 1.8 lc rgb '#ff7f0e' t 'end', '-' u 1:2:3 w p pt 5 ps 2 lc rgb '#d62728' t 'marker'
1150 15 -980
e
