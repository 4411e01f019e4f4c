$d0 << EOD
0.00165632 2.08332e-06
0.00326212 1.1284e-07
0.00597093 5.5221e-09
0.0128729 2.54826e-10
0.0276689 9.39693e-12
0.0586384 2.11737e-11
0.102389 3.94196e-11
0.215728 4.63229e-11
EOD
$d1 << EOD
0.00112996 1.49413e-10
0.00144107 2.69615e-11
0.00207903 3.82316e-11
0.00274364 6.70024e-11
0.00427094 9.91207e-11
0.00679824 1.64296e-10
0.00989367 2.61275e-10
0.0128977 4.18423e-10
EOD
$d2 << EOD
0.00256244 2.08332e-06
0.00473385 1.12838e-07
0.00900778 5.50966e-09
0.0181064 2.6173e-10
0.0342199 1.23661e-11
0.0733505 6.0929e-13
0.141843 2.97096e-13
0.281867 2.4869e-13
0.607281 1.21347e-13
EOD
$d3 << EOD
0.00189585 1.41004e-10
0.00232547 2.12319e-12
0.00316195 6.75016e-14
0.00454234 8.30447e-14
0.00645163 4.22773e-13
0.00923453 1.04805e-13
0.0145135 4.13003e-14
0.0197152 6.79456e-14
0.0296364 9.23706e-14
EOD
$d4 << EOD
0.00196454 2.65965e-12
0.00235747 1.30607e-12
0.00263223 3.36176e-13
0.00325532 1.70974e-13
0.003839 5.23581e-13
0.00470636 1.1724e-13
0.00645447 7.9492e-14
EOD
$d5 << EOD
0.0830661 0.000947263
0.332203 9.40737e-05
0.959777 9.38945e-06
2.61809 9.38245e-07
7.7342 9.38026e-08
24.1974 9.37951e-09
EOD
$d6 << EOD
0.000105672 0.0308624
0.000132823 0.00358173
0.000189363 0.000223036
0.000277342 1.48525e-05
0.000379927 9.60513e-07
0.000563842 6.34756e-08
0.000828802 4.57323e-09
0.00128693 3.54483e-10
0.00199466 2.43578e-11
0.00307279 2.46336e-12
0.00486014 1.47997e-11
EOD
$d7 << EOD
0.000156523 0.0128344
0.000190162 0.000273146
0.000213171 7.93553e-05
0.000241341 1.1136e-05
0.000301485 8.24944e-07
0.000377423 3.85177e-08
0.00048405 3.77462e-09
0.000620783 9.30826e-10
0.000766995 1.59456e-10
0.000939319 2.13936e-11
0.00124317 7.93543e-12
EOD
set terminal pngcairo size 1200,800 font ',11'
set output 'pleiades_T3.png'
set title 'work-precision: pleiades_T3 (final-state error, max norm, vs quad-precision reference)' noenhanced
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel 'CPU time per run [s]'
set ylabel 'final error'
set grid
set key outside right top noenhanced
plot $d0 using 1:2 with linespoints title 'tfem cG(2) gauss:2' lw 2 dt 1 pt 7 lc rgb '#e41a1c', \
     $d1 using 1:2 with linespoints title 'tfem cG(4) gauss:4' lw 2 dt 1 pt 7 lc rgb '#ff7f00', \
     $d2 using 1:2 with linespoints title 'tfem cG(2) gauss:2 full form' lw 2 dt 1 pt 7 lc rgb '#a65628', \
     $d3 using 1:2 with linespoints title 'tfem cG(4) gauss:4 full form' lw 2 dt 1 pt 7 lc rgb '#984ea3', \
     $d4 using 1:2 with linespoints title 'tfem cG(6) gauss:6 full form' lw 2 dt 1 pt 7 lc rgb '#377eb8', \
     $d5 using 1:2 with linespoints title 'tfem cG(1) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#4daf4a', \
     $d6 using 1:2 with linespoints title 'odeint dopri5' lw 2 dt 2 pt 6 lc rgb '#1b9e77', \
     $d7 using 1:2 with linespoints title 'odeint rkf78' lw 2 dt 2 pt 6 lc rgb '#d95f02'
