set terminal pngcairo size 1100,600 font ',11'
set output 'docking_speed.png'
set title "Docking speed, one core: simulated s per CPU s (median of 5, bars min-max); hold = 30 s servoing on the marker"
set ylabel 'simulated time / CPU time (x real time)'
set termoption noenhanced
set yrange [0:6.011]
set xrange [-0.6:5.6]
set xtics rotate by -20
set grid ytics
set key top right horizontal opaque box
set style fill solid 0.5 border -1
set boxwidth 0.6
plot 'docking_speed.dat' u 1:2:xtic(6) w boxes lc rgb '#3070b0' t 'median (CPU)',\
     '' u 1:2:3:4 w yerrorbars lc rgb 'black' pt 0 t 'min-max (CPU)',\
     '' u 1:5 w p pt 7 ps 1.2 lc rgb '#e07020' t 'median (wall clock)',\
     3 w l lw 2 dt 2 lc rgb '#c02020' t 'issue target 3x'
