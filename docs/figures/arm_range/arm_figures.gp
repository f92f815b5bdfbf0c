# Written by vdock (arm_experiment.cc); run with: gnuplot arm_figures.gp
set datafile missing NaN
set grid
set key outside right top
set terminal pngcairo size 1100,900 font 'Sans,10'
set output 'range_success.png'
set multiplot layout 2,1 title "Docking success against platform offset, one axis at a time (curves offset vertically to stay apart)"
set yrange [-0.1:1.3]
set ytics ('failed' 0, 'docked' 1)
set xlabel 'translation offset (mm)'
set autoscale x
plot 'range_classic_x.dat' u 1:($2+0) w lp pt 5 lc 1 dt 1 t 'classic x', 'range_classic_y.dat' u 1:($2+0.06) w lp pt 7 lc 2 dt 1 t 'classic y', 'range_classic_z.dat' u 1:($2+0.12) w lp pt 9 lc 3 dt 1 t 'classic z', 'range_learned_x.dat' u 1:($2+0.02) w lp pt 5 lc 1 dt 2 t 'learned x', 'range_learned_y.dat' u 1:($2+0.08) w lp pt 7 lc 2 dt 2 t 'learned y', 'range_learned_z.dat' u 1:($2+0.14) w lp pt 9 lc 3 dt 2 t 'learned z'
set xlabel 'rotation offset (deg)'
set autoscale x
plot 'range_classic_rx.dat' u 1:($2+0) w lp pt 5 lc 1 dt 1 t 'classic rx', 'range_classic_ry.dat' u 1:($2+0.06) w lp pt 7 lc 2 dt 1 t 'classic ry', 'range_classic_rz.dat' u 1:($2+0.12) w lp pt 9 lc 3 dt 1 t 'classic rz', 'range_learned_rx.dat' u 1:($2+0.02) w lp pt 5 lc 1 dt 2 t 'learned rx', 'range_learned_ry.dat' u 1:($2+0.08) w lp pt 7 lc 2 dt 2 t 'learned ry', 'range_learned_rz.dat' u 1:($2+0.14) w lp pt 9 lc 3 dt 2 t 'learned rz'
unset multiplot
set ytics auto
set output 'range_error.png'
set multiplot layout 2,1 title "Final position error of the estimate against platform offset"
set yrange [0:*]
set ylabel 'position error (mm)'
set logscale y
set yrange [0.01:*]
set xlabel 'translation offset (mm)'
plot 'range_classic_x.dat' u 1:3 w lp pt 5 lc 1 dt 1 t 'classic x', 'range_classic_y.dat' u 1:3 w lp pt 7 lc 2 dt 1 t 'classic y', 'range_classic_z.dat' u 1:3 w lp pt 9 lc 3 dt 1 t 'classic z', 'range_learned_x.dat' u 1:3 w lp pt 5 lc 1 dt 2 t 'learned x', 'range_learned_y.dat' u 1:3 w lp pt 7 lc 2 dt 2 t 'learned y', 'range_learned_z.dat' u 1:3 w lp pt 9 lc 3 dt 2 t 'learned z'
set xlabel 'rotation offset (deg)'
plot 'range_classic_rx.dat' u 1:3 w lp pt 5 lc 1 dt 1 t 'classic rx', 'range_classic_ry.dat' u 1:3 w lp pt 7 lc 2 dt 1 t 'classic ry', 'range_classic_rz.dat' u 1:3 w lp pt 9 lc 3 dt 1 t 'classic rz', 'range_learned_rx.dat' u 1:3 w lp pt 5 lc 1 dt 2 t 'learned rx', 'range_learned_ry.dat' u 1:3 w lp pt 7 lc 2 dt 2 t 'learned ry', 'range_learned_rz.dat' u 1:3 w lp pt 9 lc 3 dt 2 t 'learned rz'
unset multiplot
