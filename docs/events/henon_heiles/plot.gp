# gnuplot plot.gp (in this folder): written by tfem plot
set terminal pngcairo size 900,560 noenhanced
set datafile separator ','
set key outside right
set xlabel 't'
set output 'coordinates.png'
set title 'coordinates'
plot 'trajectory.csv' every ::1 using 1:2 with lines title 'q1', 'trajectory.csv' every ::1 using 1:3 with lines title 'q2'
set output 'phase.png'
set title 'phase portrait'
set xlabel 'q'
set ylabel 'p'
plot 'trajectory.csv' every ::1 using 2:4 with lines title 'q1, p1', 'trajectory.csv' every ::1 using 3:5 with lines title 'q2, p2'
set xlabel 't'
set ylabel ''
set logscale y
set format y '%.0e'
set output 'energy.png'
set title '|H - H0|'
plot 'trajectory.csv' every ::1 using 1:(abs($6 - (0.12499999999999999))) with lines title '|H - H0|'
set output 'section.png'
set title 'events: q2, p2 (482 points)'
unset logscale y
set format y '%g'
set xlabel 'q2'
set ylabel 'p2'
plot 'events.csv' every ::1 using 4:6 with points pointtype 7 pointsize 0.3 title ''
