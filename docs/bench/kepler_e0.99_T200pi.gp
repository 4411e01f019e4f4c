$d0 << EOD
0.00846427 8.57671
0.0159588 1.59572
0.0334015 0.0540679
0.0700506 0.00213859
0.148869 9.17024e-05
0.292556 4.3536e-06
0.630341 3.07972e-07
EOD
$d1 << EOD
0.00572649 1.80944
0.00785495 0.00230457
0.0133549 7.65651e-05
0.0226433 3.52918e-06
0.0398103 3.97903e-08
0.0663202 2.35467e-07
0.114632 1.48161e-09
0.199277 2.01898e-07
0.342458 2.69449e-07
EOD
$d2 << EOD
0.00519212 0.181997
0.00657433 0.00157156
0.00826055 7.33842e-07
0.0128703 7.74092e-07
0.0195903 1.2363e-05
0.029213 1.43885e-05
0.0453585 6.12997e-07
0.0691205 1.39309e-07
0.107996 7.08752e-08
EOD
$d3 << EOD
0.00512853 3.96544e-05
0.00654541 0.000107535
0.00729906 8.08843e-05
0.00949972 2.57322e-06
0.0110936 3.80852e-05
0.0146124 2.75224e-05
0.0207586 3.65527e-06
EOD
$d4 << EOD
0.00043931 14.1492
0.00104883 14.1294
0.00165363 9.06583
0.00293519 0.115415
0.00512483 0.000914602
0.00962262 3.53111e-06
EOD
$d5 << EOD
0.000815659 13.1336
0.00132725 9.41666
0.00221279 0.0082358
0.00391427 6.48405e-05
0.00703418 8.71713e-06
0.0125234 6.22369e-05
EOD
$d6 << EOD
0.108701 11.6855
0.336085 5.69281
1.20996 0.770082
3.65992 0.077302
EOD
$d7 << EOD
0.0011269 14.1571
0.00127033 14.0858
0.00179649 13.4882
0.00228686 11.3737
0.00325882 6.54285
0.00459803 1.23112
0.00641845 0.149913
0.0095054 0.0163508
0.0142217 0.00171235
0.0215217 0.000179622
EOD
$d8 << EOD
0.000672508 14.1581
0.00148507 14.1536
0.00136463 14.1743
0.00153811 14.1139
0.00183267 13.7228
0.0023279 10.7266
0.00287639 3.78009
0.00366103 0.316236
0.00465005 0.00868419
0.00523531 9.04835e-05
0.0068911 2.75336e-05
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
     $d4 using 1:2 with linespoints title 'tfem cG(4) gauss:4 reversible steps' lw 2 dt 1 pt 7 lc rgb '#377eb8', \
     $d5 using 1:2 with linespoints title 'tfem cG(6) gauss:6 reversible steps' lw 2 dt 1 pt 7 lc rgb '#4daf4a', \
     $d6 using 1:2 with linespoints title 'tfem cG(1) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#000000', \
     $d7 using 1:2 with linespoints title 'odeint dopri5' lw 2 dt 2 pt 6 lc rgb '#1b9e77', \
     $d8 using 1:2 with linespoints title 'odeint rkf78' lw 2 dt 2 pt 6 lc rgb '#d95f02'
