# Written by vdock (arm_experiment.cc); run with: gnuplot arm_figures.gp
set datafile missing NaN
set grid
set key outside right top
set terminal pngcairo size 1000,500 font 'Sans,10'
set output 'fig11_dock_time.png'
set title "Fig. 11 style: docking time per trial (red crosses: failed, no time), Table A3 (docking time)"
set xlabel 'trial (table row)'
set xtics 1
set xrange [0.4:10.600000]
set boxwidth 0.200000
set ylabel 'dock time (s)'
set yrange [0:*]
plot 'plot_classic.dat' u ($1+-0.3):5 w boxes fs solid 0.8 lc rgb '#1f77b4' t 'vdock classic', 'plot_learned.dat' u ($1+-0.1):5 w boxes fs solid 0.8 lc rgb '#2ca02c' t 'vdock learned', 'plot_seed.dat' u ($1+0.1):4 w boxes fs pattern 4 lc rgb '#ff7f0e' t 'seed 003 OpenCV', 'plot_seed.dat' u ($1+0.3):11 w boxes fs pattern 5 lc rgb '#d62728' t 'seed 003 YOLOv8', 'plot_classic.dat' u ($1+-0.300000):($7 > 0 ? NaN : 0.3) w p pt 2 ps 2 lw 2 lc rgb '#e41a1c' t 'vdock failed', 'plot_learned.dat' u ($1+-0.100000):($7 > 0 ? NaN : 0.3) w p pt 2 ps 2 lw 2 lc rgb '#e41a1c' notitle, 'plot_seed.dat' u ($1+0.100000):($5 > 0 ? NaN : 0.3) w p pt 2 ps 2 lw 2 lc rgb '#e41a1c' t 'seed failed', 'plot_seed.dat' u ($1+0.300000):($12 > 0 ? NaN : 0.3) w p pt 2 ps 2 lw 2 lc rgb '#e41a1c' notitle
