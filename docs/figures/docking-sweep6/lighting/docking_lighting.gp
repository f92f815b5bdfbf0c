set terminal pngcairo size 1100,800 font 'Sans,11'
set output 'docking_lighting.png'
set multiplot layout 2,1 title 'Consecutive dockings at 40 FTU while the light steps from day to night (seed 000 Figs. 10-12)'
set grid
set xrange [0.5:17.5]
set xtics 1
set style fill solid 0.6
set key top right box opaque
set title 'Illuminance per docking (seed 000 Fig. 10; its steps between 1280 and 80 lx are not given, ours geometric)'
set xlabel 'docking trial'
set ylabel 'illuminance [lx]'
set yrange [0:1400]
plot 'docking_lighting.dat' u 1:2:(0.6) w boxes lc rgb '#e0b030' t 'illuminance'
set title 'Docking time per trial'
set ylabel 'time [s]'
set yrange [0:62]
plot 'docking_lighting.dat' u 1:3 w lp lw 2 pt 7 ps 1.5 lc rgb '#2060c0' t 'vdock: docked at',\
 '' u 1:4 w p pt 2 ps 2.5 lw 2 lc rgb '#c02020' t 'vdock: not docked (timeout)',\
 25 w l dt 2 lw 2 lc rgb '#404040' t 'seed 000: 25 s (80 lx, Fig. 12)',\
 20 w l dt 3 lw 2 lc rgb '#808080' t 'seed 000: about 20 s (1280 lx, Fig. 11)'
unset multiplot
