set terminal pngcairo size 1200,800 font 'Sans,10'
set output 'detection.png'
set multiplot layout 2,2 title 'Detection rate (pose within 20 mm of truth) against turbidity, image sets ["a","b","c"]'
set grid
set xlabel 'turbidity (FTU)'
set xrange [-2:62]
set datafile missing 'nan'
set ylabel 'detection rate'
set yrange [-0.02:1.05]
set key bottom left
set title 'day, LEDs on'
plot 'plot_data/rmga_day_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_day_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_day_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_day_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
set title 'day, LEDs off'
plot 'plot_data/rmga_day_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_day_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_day_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_day_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
set title 'night, LEDs on'
plot 'plot_data/rmga_night_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_night_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_night_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_night_on.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
set title 'night, LEDs off'
plot 'plot_data/rmga_night_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_night_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_night_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_night_off.dat' u 1:2 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
unset multiplot
unset logscale y
set terminal pngcairo size 1200,800 font 'Sans,10'
set output 'position_error.png'
set multiplot layout 2,2 title 'Median position error of detections against turbidity, image sets ["a","b","c"]'
set grid
set xlabel 'turbidity (FTU)'
set xrange [-2:62]
set datafile missing 'nan'
set ylabel 'median position error (mm)'
set logscale y
set yrange [0.1:30]
set key top left
set title 'day, LEDs on'
plot 'plot_data/rmga_day_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_day_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_day_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_day_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
set title 'day, LEDs off'
plot 'plot_data/rmga_day_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_day_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_day_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_day_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
set title 'night, LEDs on'
plot 'plot_data/rmga_night_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_night_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_night_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_night_on.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
set title 'night, LEDs off'
plot 'plot_data/rmga_night_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#c03020' t 'rmga' noenhanced, 'plot_data/rmga_norefine_night_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#e09020' t 'rmga_norefine' noenhanced, 'plot_data/blobs_night_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#2060c0' t 'blobs' noenhanced, 'plot_data/apriltag_night_off.dat' u 1:3 w lp pt 7 lw 2 lc rgb '#208040' t 'apriltag' noenhanced
unset multiplot
unset logscale y
