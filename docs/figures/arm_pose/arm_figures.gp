# Written by vdock (arm_experiment.cc); run with: gnuplot arm_figures.gp
set datafile missing NaN
set grid
set key outside right top
set terminal pngcairo size 1000,900 font 'Sans,10'
set output 'fig10_pose_error.png'
set multiplot layout 2,1 title "Fig. 10 style: estimate errors under different poses, Table A2 (position and attitude changes)"
set xlabel 'trial (table row)'
set xtics 1
set xrange [0.4:10.600000]
set boxwidth 0.200000
set yrange [0:*]
set ylabel 'position error (mm)'
plot 'plot_classic.dat' u ($1+-0.3):3 w boxes fs solid 0.8 lc rgb '#1f77b4' t 'vdock classic', 'plot_learned.dat' u ($1+-0.1):3 w boxes fs solid 0.8 lc rgb '#2ca02c' t 'vdock learned', 'plot_seed.dat' u ($1+0.1):2 w boxes fs pattern 4 lc rgb '#ff7f0e' t 'seed 003 OpenCV', 'plot_seed.dat' u ($1+0.3):9 w boxes fs pattern 5 lc rgb '#d62728' t 'seed 003 YOLOv8'
set ylabel 'attitude error (deg)'
plot 'plot_classic.dat' u ($1+-0.3):4 w boxes fs solid 0.8 lc rgb '#1f77b4' t 'vdock classic', 'plot_learned.dat' u ($1+-0.1):4 w boxes fs solid 0.8 lc rgb '#2ca02c' t 'vdock learned', 'plot_seed.dat' u ($1+0.1):3 w boxes fs pattern 4 lc rgb '#ff7f0e' t 'seed 003 OpenCV', 'plot_seed.dat' u ($1+0.3):10 w boxes fs pattern 5 lc rgb '#d62728' t 'seed 003 YOLOv8'
unset multiplot
