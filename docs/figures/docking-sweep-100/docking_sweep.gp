set terminal pngcairo size 1300,500 font 'Sans,10'
set output 'docking_sweep.png'
set grid
set key top left box opaque font 'Sans,9'
set multiplot layout 1,2 title '100 seeded docking runs: start +-150 mm, +-20 deg, current 0.1 m/s, 0-50 FTU, 80-1280 lx: 100 docked'
set title 'Outcome against turbidity and start yaw offset'
set xlabel 'turbidity [FTU]'
set ylabel 'start yaw offset [deg]'
set xrange [-1:51]
set yrange [-22:28]
plot 'sweep_docked.dat' u 1:3 w p pt 7 ps 1.2 lc rgb '#20a040' t 'docked',\
 'sweep_failed.dat' u 1:3 w p pt 2 ps 2 lw 2 lc rgb '#c02020' t 'not docked'
set title 'Dock time (docked) or end of run (not docked)'
set ylabel 'time [s]'
set yrange [0:65]
plot 'sweep_docked.dat' u 1:4 w p pt 7 ps 1.2 lc rgb '#20a040' t 'docked at',\
 'sweep_failed.dat' u 1:4 w p pt 2 ps 2 lw 2 lc rgb '#c02020' t 'not docked (timeout)'
unset multiplot
