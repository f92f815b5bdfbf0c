set terminal pngcairo size 900,600 font 'Sans,11'
set grid
set key top right box opaque
set xlabel 'turbidity [FTU]'
set output 'fitness_turbidity.png'
set title 'Fitness of the still marker at 600 mm against turbidity (day 1280 lx, night 80 lx)'
set ylabel 'fitness F'
set yrange [0:1.4]
plot 'fitness_turbidity.dat' u 1:2 w lp lw 2 pt 7 lc rgb '#d08000' t 'seed-faithful F, day',\
 '' u 1:3 w lp lw 2 pt 7 lc rgb '#2040a0' t 'seed-faithful F, night',\
 '' u 1:4 w lp lw 2 pt 5 dt 2 lc rgb '#d08000' t 'vdock RM-GA F, day',\
 '' u 1:5 w lp lw 2 pt 5 dt 2 lc rgb '#2040a0' t 'vdock RM-GA F, night',\
 'seed000_fig9.dat' u 1:2 w p pt 9 ps 2.5 lc rgb '#d08000' t 'seed 000 Fig. 9, day',\
 '' u 1:3 w p pt 11 ps 2.5 lc rgb '#2040a0' t 'seed 000 Fig. 9, night'
set output 'fitness_turbidity_ratio.png'
set title 'Fitness relative to clear water, against turbidity (seed 000 Fig. 9 end points)'
set ylabel 'F / F(0 FTU)'
set yrange [0:1.3]
plot 'fitness_turbidity.dat' u 1:6 w lp lw 2 pt 7 lc rgb '#d08000' t 'seed-faithful, day',\
 '' u 1:7 w lp lw 2 pt 7 lc rgb '#2040a0' t 'seed-faithful, night',\
 '' u 1:8 w lp lw 2 pt 5 dt 2 lc rgb '#d08000' t 'vdock RM-GA, day',\
 '' u 1:9 w lp lw 2 pt 5 dt 2 lc rgb '#2040a0' t 'vdock RM-GA, night',\
 'seed000_fig9.dat' u 1:4 w lp pt 9 ps 2.5 lc rgb '#d08000' dt 3 t 'seed 000, day (1.3 -> 0.1)',\
 '' u 1:5 w lp pt 11 ps 2.5 lc rgb '#2040a0' dt 3 t 'seed 000, night (0.6 -> 0.1)'
