set terminal pngcairo size 900,480 font "Sans,10"
set output 'recall_by_condition.png'
set title "Learned detector on the Cycles validation set (150 views): within 10 mm, by condition"
set ylabel "recall (detected within 10 mm / views)"
set xlabel "bore interior | rim finish | seed-003 range (views)"
set yrange [0:1.25]
set ytics 0,0.2,1
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set xtics rotate by -30
set key top left
set grid ytics
plot 'recall_by_condition.dat' using 3:xtic(1) title 'before (main: coarse fallback as the network gave it)' lc rgb '#999999', \
     '' using 4 title 'after (coarse detections redone with the depth)' lc rgb '#2060c0'
