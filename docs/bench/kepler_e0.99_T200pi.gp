$d0 << EOD
0.0107412 6.3389
0.0207353 0.316505
0.0439045 0.0184358
0.0923556 0.000792278
0.196951 3.45669e-05
0.387637 1.44765e-06
0.831027 4.50087e-08
EOD
$d1 << EOD
0.00628295 1.40356
0.00975468 0.0121039
0.0171121 0.000130385
0.0294841 2.11048e-06
0.0517586 1.90072e-08
0.0840687 4.28618e-07
0.149704 6.02458e-07
0.253286 1.18421e-07
0.445759 6.59652e-07
EOD
$d2 << EOD
0.00594659 0.28022
0.00706709 0.00158179
0.0106743 8.53427e-06
0.0165066 3.48101e-06
0.0250203 2.76076e-05
0.0375942 2.3655e-06
0.0593959 7.19646e-07
0.0895054 2.11316e-07
0.146931 1.59408e-07
EOD
$d3 << EOD
0.00585318 6.61789e-05
0.00758364 5.56652e-05
0.00831436 6.74046e-05
0.0101452 6.95464e-05
0.0133107 5.39668e-05
0.0180256 8.59676e-06
0.0268935 3.08494e-06
EOD
$d4 << EOD
0.000417869 14.1492
0.00100073 14.1294
0.00160687 9.06583
0.00279132 0.115415
0.00501502 0.000914602
0.00932316 3.53111e-06
EOD
$d5 << EOD
0.000797537 13.1336
0.0012983 9.41666
0.00218119 0.0082358
0.00385236 6.48405e-05
0.00692378 8.71713e-06
0.0123143 6.22369e-05
EOD
$d6 << EOD
0.0686717 10.5564
0.194877 4.14058
0.555959 0.472121
1.62346 0.0472784
EOD
$d7 << EOD
0.00109361 14.1571
0.00125177 14.0858
0.00176887 13.4882
0.00224464 11.3737
0.00319808 6.54285
0.00448853 1.23112
0.00625155 0.149913
0.00928083 0.0163508
0.0138579 0.00171235
0.0210294 0.000179622
EOD
$d8 << EOD
0.000640256 14.1581
0.00141868 14.1536
0.00129793 14.1743
0.00144966 14.1139
0.0017268 13.7228
0.00215985 10.7266
0.00275609 3.78009
0.00352457 0.316236
0.00444242 0.00868419
0.00500647 9.04835e-05
0.00658164 2.75336e-05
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
