set terminal pngcairo size 1200,500 font 'Sans,10'
set output 'led_optimize.png'
set grid ytics
set bmargin 4
set style fill solid 0.7
set yrange [0:1.1]
set xrange [-0.6:2.6]
set xtics ("8.6 FTU, 0 lx\nchosen 12/6/1 mA" 0, "40 FTU, 80 lx\nchosen 6/5/16 mA" 1, "40 FTU, 1280 lx\nchosen 15/16/16 mA" 2)
set key top right box opaque font 'Sans,9'
set multiplot layout 1,2 title 'LED currents chosen automatically vs seed 002 (8 held-out poses, 4 frames each)'
set title 'RM-GA detection (within 20 mm of truth)'
set ylabel 'detection rate'
plot 'led_optimize.dat' u ($1-0.27):2:(0.25) w boxes lc rgb '#2060c0' t 'chosen',\
 '' u 1:3:(0.25) w boxes lc rgb '#909090' t 'seed 002: 7/11/2 mA',\
 '' u ($1+0.27):4:(0.25) w boxes lc rgb '#d0a060' t 'seed 002 initial: 6/6/1 mA'
set title 'RM-GA fitness (mean over frames)'
set ylabel 'fitness F'
plot 'led_optimize.dat' u ($1-0.27):5:(0.25) w boxes lc rgb '#2060c0' t 'chosen',\
 '' u 1:6:(0.25) w boxes lc rgb '#909090' t 'seed 002: 7/11/2 mA',\
 '' u ($1+0.27):7:(0.25) w boxes lc rgb '#d0a060' t 'seed 002 initial: 6/6/1 mA'
unset multiplot
