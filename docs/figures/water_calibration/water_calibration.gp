set terminal pngcairo size 1400,420 font 'Sans,10'
set output 'docs/figures/water_calibration/water_calibration.png'
set multiplot layout 1,3 title 'Seed-faithful fitness at 600 mm, fitted k_{ftu} = 0.159492 /m per FTU, veil factor v = 0.45'
set xlabel 'turbidity (FTU)'
set grid
set key top right
set ylabel 'fitness F (seed 002 Eq. 1)'
set yrange [0:1.05]
plot 'docs/figures/water_calibration/curve.csv' u 1:2 w lp pt 7 lc rgb '#d08000' t 'sim day 1280 lx', '' u 1:3 w lp pt 5 lc rgb '#2040a0' t 'sim night 80 lx'
set ylabel 'F / F(0 FTU)'
set yrange [0:1.4]
set key top right font ',9'
plot 'docs/figures/water_calibration/curve.csv' u 1:4 w lp pt 7 lc rgb '#d08000' t 'sim day', '' u 1:5 w lp pt 5 lc rgb '#2040a0' t 'sim night', '-' w p pt 9 ps 2 lc rgb '#d08000' t 'seed 000 day (1.3 -> 0.1)', '-' w p pt 11 ps 2 lc rgb '#2040a0' t 'seed 000 night (0.6 -> 0.1)'
0 1
50.2 0.0769231
e
0 1
50.2 0.166667
e
set xlabel 'ambient veil factor v'
set ylabel 'calibration cost (best k_{ftu})'
set logscale xy
set autoscale y
unset key
plot 'docs/figures/water_calibration/cost.csv' u 1:3 w lp pt 7 lc rgb '#404040'
unset multiplot
