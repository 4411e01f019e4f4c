set terminal pngcairo size 900,600
set output 'docs/stress/brouwer.png'
set datafile separator ','
set logscale xy
set format y '10^{%L}'
set format x '10^{%L}'
set xlabel 'steps n'
set ylabel '|H_n - H_0|'
set key top left
set grid
set title "Brouwer's law: pendulum, cG(1) exact, h = 0.01"
plot 'docs/stress/brouwer.csv' using 1:($2 > 0 ? $2 : NaN) with linespoints pt 7 ps 0.5 title 'compensated (fit 0.49)', \
     '' using 1:($4 > 0 ? $4 : NaN) with linespoints pt 5 ps 0.5 title 'plain summation (fit 0.49)', \
     5.1937e-19*sqrt(x) with lines dt 2 lc rgb 'gray' title 'sqrt(n)'
