$d0 << EOD
0.0095878 8.57674
0.0191109 1.59586
0.0393243 0.0540685
0.0842806 0.00213902
0.158288 9.17033e-05
0.340358 4.68815e-06
0.731411 2.03299e-07
EOD
$d1 << EOD
0.00656779 1.80945
0.00951847 0.00241411
0.0152552 7.38795e-05
0.0270196 3.44396e-06
0.0455735 3.10079e-07
0.0745426 5.28299e-08
0.131529 2.33343e-08
0.232564 3.00592e-07
0.418899 1.05651e-07
EOD
$d2 << EOD
0.00621115 0.181844
0.00795605 0.00131768
0.00985437 9.1949e-06
0.0155196 1.67727e-06
0.0246801 8.1775e-07
0.0332575 4.49039e-08
0.053671 2.83823e-07
0.0850638 1.10337e-07
0.135989 3.45196e-07
EOD
$d3 << EOD
0.00596103 0.00013067
0.00764159 3.23456e-06
0.00858936 1.78501e-07
0.0105706 1.71284e-07
0.0132051 1.65182e-06
0.0168001 2.51696e-07
0.0224665 1.29374e-06
EOD
$d4 << EOD
0.119856 11.6855
0.358375 5.69281
1.3267 0.770082
4.03667 0.077302
EOD
$d5 << EOD
0.00122704 14.1571
0.0014046 14.0858
0.00197904 13.4882
0.00254207 11.3737
0.00354954 6.54285
0.00501212 1.23112
0.00694533 0.149913
0.0106222 0.0163508
0.015979 0.00171235
0.0238543 0.000179622
EOD
$d6 << EOD
0.000773704 14.1581
0.0016706 14.1536
0.00152892 14.1743
0.00171614 14.1139
0.00207913 13.7228
0.00257649 10.7266
0.0033057 3.78009
0.00415457 0.316236
0.00528509 0.00868419
0.00603134 9.04835e-05
0.00800061 2.75336e-05
EOD
set terminal pngcairo size 1200,800 font ',11'
set output 'kepler_e0.99_T200pi.png'
set title 'work-precision: kepler_e0.99_T200pi (final-state error, max norm, vs quad-precision reference)' noenhanced
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel 'CPU time per run [s]'
set ylabel 'final error'
set grid
set key outside right top noenhanced
plot $d0 using 1:2 with linespoints title 'tfem cG(2) gauss:2' lw 2 dt 1 pt 7 lc rgb '#e41a1c', \
     $d1 using 1:2 with linespoints title 'tfem cG(3) gauss:3' lw 2 dt 1 pt 7 lc rgb '#ff7f00', \
     $d2 using 1:2 with linespoints title 'tfem cG(4) gauss:4' lw 2 dt 1 pt 7 lc rgb '#a65628', \
     $d3 using 1:2 with linespoints title 'tfem cG(6) gauss:6' lw 2 dt 1 pt 7 lc rgb '#984ea3', \
     $d4 using 1:2 with linespoints title 'tfem cG(1) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#377eb8', \
     $d5 using 1:2 with linespoints title 'odeint dopri5' lw 2 dt 2 pt 6 lc rgb '#1b9e77', \
     $d6 using 1:2 with linespoints title 'odeint rkf78' lw 2 dt 2 pt 6 lc rgb '#d95f02'
