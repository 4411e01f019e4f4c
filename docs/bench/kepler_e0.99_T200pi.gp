$d0 << EOD
0.0107713 6.3389
0.0208796 0.316505
0.0438083 0.0184358
0.0923631 0.000792278
0.198105 3.45669e-05
0.389568 1.44765e-06
0.829284 4.50087e-08
EOD
$d1 << EOD
0.00633211 1.40356
0.00972447 0.0121039
0.0171362 0.000130385
0.0295872 2.11048e-06
0.0519161 1.90072e-08
0.0838468 4.28618e-07
0.149921 6.02458e-07
0.25348 1.18421e-07
0.444748 6.59652e-07
EOD
$d2 << EOD
0.005959 0.28022
0.00701328 0.00158179
0.0106382 8.53427e-06
0.0164487 3.48101e-06
0.0249086 2.76076e-05
0.0372992 2.3655e-06
0.0591755 7.19646e-07
0.0891609 2.11316e-07
0.146593 1.59408e-07
EOD
$d3 << EOD
0.00591781 6.61789e-05
0.00758192 5.56652e-05
0.00841438 6.74046e-05
0.0102551 6.95464e-05
0.0132957 5.39668e-05
0.018048 8.59676e-06
0.0268497 3.08494e-06
EOD
$d4 << EOD
0.000419625 14.1492
0.00100464 14.1294
0.00161501 9.06583
0.00281028 0.115415
0.00504865 0.000914602
0.009368 3.53111e-06
EOD
$d5 << EOD
0.000817435 13.1336
0.0013161 9.41666
0.00220378 0.0082358
0.00385113 6.48405e-05
0.00691 8.71713e-06
0.0122891 6.22369e-05
EOD
$d6 << EOD
0.0683042 10.5564
0.194364 4.14058
0.553036 0.472121
1.61909 0.0472784
EOD
$d7 << EOD
0.00108226 14.1571
0.00124329 14.0858
0.00175305 13.4882
0.00231485 11.3737
0.0032098 6.54285
0.00447695 1.23112
0.00622236 0.149913
0.00934777 0.0163508
0.0138382 0.00171235
0.0208814 0.000179622
EOD
$d8 << EOD
0.000630502 14.1581
0.00139928 14.1536
0.0012927 14.1743
0.0014544 14.1139
0.00173072 13.7228
0.00212726 10.7266
0.00272004 3.78009
0.0034763 0.316236
0.00442791 0.00868419
0.00496412 9.04835e-05
0.00655041 2.75336e-05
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
