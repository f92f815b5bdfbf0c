# Written by vdock (arm_experiment.cc); run with: gnuplot arm_figures.gp
set datafile missing NaN
set grid
set key outside right top
set terminal pngcairo size 1000,800 font 'Sans,10'
set output 'fig8_spatial.png'
set title "Fig. 8 style: true and estimated connector positions, Table A1 (position changes)"
set xlabel 'x (mm, base)'
set ylabel 'y (mm, base)'
set zlabel 'z (mm, base)' rotate parallel
set ticslevel 0
set view 60,30
splot 'plot_classic.dat' u 8:9:10 w p pt 6 ps 2.2 lw 2 lc rgb 'black' t 'true (platform)', 'plot_classic.dat' u 11:12:13 w p pt 7 ps 1.0 lc rgb '#1f77b4' t 'vdock classic estimate', 'plot_learned.dat' u 11:12:13 w p pt 7 ps 1.0 lc rgb '#2ca02c' t 'vdock learned estimate', 'plot_seed.dat' u 6:7:8 w p pt 2 ps 1.2 lc rgb '#ff7f0e' t 'seed 003 OpenCV', 'plot_seed.dat' u 13:14:15 w p pt 4 ps 1.2 lc rgb '#d62728' t 'seed 003 YOLOv8'
set output 'fig9_position_error.png'
set terminal pngcairo size 1000,500 font 'Sans,10'
set title "Fig. 9 style: position error of the estimate, Table A1 (position changes)"
set xlabel 'trial (table row)'
set xtics 1
set xrange [0.4:10.600000]
set boxwidth 0.200000
set ylabel 'position error (mm)'
set yrange [0:*]
plot 'plot_classic.dat' u ($1+-0.3):3 w boxes fs solid 0.8 lc rgb '#1f77b4' t 'vdock classic', 'plot_learned.dat' u ($1+-0.1):3 w boxes fs solid 0.8 lc rgb '#2ca02c' t 'vdock learned', 'plot_seed.dat' u ($1+0.1):2 w boxes fs pattern 4 lc rgb '#ff7f0e' t 'seed 003 OpenCV', 'plot_seed.dat' u ($1+0.3):9 w boxes fs pattern 5 lc rgb '#d62728' t 'seed 003 YOLOv8'
