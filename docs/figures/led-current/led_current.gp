set terminal pngcairo size 1500,480 font 'Sans,10'
set grid
set xlabel 'LED current [mA]'
set xrange [-0.5:16.5]
set yrange [0:1.05]
set key bottom right box opaque font 'Sans,9'
set output 'led_current_red.png'
set multiplot layout 1,3 title 'red LED swept (green 6, blue 1 mA), 8.6 FTU, 0 lx, 600 mm (seed 002 Fig. 9)'
set title '(a) F'
set ylabel 'fitness'
plot 'led_current_red.dat' u 1:2 w lp lw 2 pt 7 lc rgb '#c02020' t 'seed-faithful (true pose)', '' u 1:5 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
set title '(b) F hue'
set ylabel 'fitness'
plot 'led_current_red.dat' u 1:3 w lp lw 2 pt 7 lc rgb '#c02020' t 'seed-faithful (true pose)', '' u 1:6 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
set title '(c) F Bd'
set ylabel 'fitness'
plot 'led_current_red.dat' u 1:4 w lp lw 2 pt 7 lc rgb '#c02020' t 'seed-faithful (true pose)', '' u 1:7 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
unset multiplot
set output 'led_current_green.png'
set multiplot layout 1,3 title 'green LED swept (red 6, blue 1 mA), 8.6 FTU, 0 lx, 600 mm (seed 002 Fig. 10)'
set title '(a) F'
set ylabel 'fitness'
plot 'led_current_green.dat' u 1:2 w lp lw 2 pt 7 lc rgb '#20a020' t 'seed-faithful (true pose)', '' u 1:5 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
set title '(b) F hue'
set ylabel 'fitness'
plot 'led_current_green.dat' u 1:3 w lp lw 2 pt 7 lc rgb '#20a020' t 'seed-faithful (true pose)', '' u 1:6 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
set title '(c) F Bd'
set ylabel 'fitness'
plot 'led_current_green.dat' u 1:4 w lp lw 2 pt 7 lc rgb '#20a020' t 'seed-faithful (true pose)', '' u 1:7 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
unset multiplot
set output 'led_current_blue.png'
set multiplot layout 1,3 title 'blue LED swept (red 6, green 6 mA), 8.6 FTU, 0 lx, 600 mm (seed 002 Fig. 11)'
set title '(a) F'
set ylabel 'fitness'
plot 'led_current_blue.dat' u 1:2 w lp lw 2 pt 7 lc rgb '#2040c0' t 'seed-faithful (true pose)', '' u 1:5 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
set title '(b) F hue'
set ylabel 'fitness'
plot 'led_current_blue.dat' u 1:3 w lp lw 2 pt 7 lc rgb '#2040c0' t 'seed-faithful (true pose)', '' u 1:6 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
set title '(c) F Bd'
set ylabel 'fitness'
plot 'led_current_blue.dat' u 1:4 w lp lw 2 pt 7 lc rgb '#2040c0' t 'seed-faithful (true pose)', '' u 1:7 w lp lw 2 pt 5 dt 2 lc rgb '#404040' t 'vdock RM-GA'
unset multiplot
set terminal pngcairo size 900,500 font 'Sans,11'
set output 'led_table3.png'
set title 'Seed 002 Table III combinations (red 7 mA; green 9-11, blue 2-4 mA), 8.9 FTU, 0 lx'
set xlabel 'combination'
set ylabel 'fitness'
set yrange [0:1.05]
set xrange [-0.6:8.6]
set xtics ('A 9/2' 0, 'B 9/3' 1, 'C 9/4' 2, 'D 10/2' 3, 'E 10/3' 4, 'F 10/4' 5, 'G 11/2' 6, 'H 11/3' 7, 'I 11/4' 8)
set key top right box opaque
set style fill solid 0.6
plot 'led_table3.dat' u ($1-0.27):2:(0.25) w boxes lc rgb '#909090' t 'seed 002 Table III',\
 '' u 1:3:(0.25) w boxes lc rgb '#2060c0' t 'vdock RM-GA',\
 '' u ($1+0.27):4:(0.25) w boxes lc rgb '#d08000' t 'seed-faithful (true pose)'
