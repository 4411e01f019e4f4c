$d0 << EOD
7.38704e-05 0.0403547
0.000252576 0.00260417
0.000815983 0.000163078
0.00278233 1.01936e-05
0.0100193 6.37104e-07
0.0371779 3.9819e-08
0.140069 2.48869e-09
EOD
$d1 << EOD
3.51912e-05 0.000139535
5.79651e-05 9.1133e-05
0.000100183 5.74673e-06
0.000179511 3.59684e-07
0.000332133 2.24882e-08
0.00061681 1.40564e-09
0.00118288 8.7857e-11
0.00225469 5.49251e-12
0.00440339 3.46327e-13
EOD
$d2 << EOD
3.0142e-05 0.00287735
4.41755e-05 7.75642e-05
6.98769e-05 9.77197e-08
0.000120405 1.79333e-09
0.000212459 2.81266e-11
0.000391095 4.36762e-13
0.000749154 4.53804e-15
0.00141215 6.30052e-15
EOD
$d3 << EOD
2.58396e-05 0.00435905
3.86087e-05 6.447e-05
6.04131e-05 2.02051e-07
9.85869e-05 7.69567e-11
0.000173002 3.00933e-13
0.000311587 2.72005e-15
0.000582999 1.69309e-15
0.0010837 1.58207e-15
EOD
$d4 << EOD
3.22066e-05 0.000432363
4.55865e-05 4.43631e-06
6.88358e-05 4.5384e-09
0.000114085 2.90101e-13
0.000192652 3.19883e-15
0.000345865 4.01068e-15
0.000639831 3.86496e-15
EOD
$d5 << EOD
3.52651e-05 3.81393e-05
5.08334e-05 2.32078e-07
7.81592e-05 9.30311e-11
0.000124288 3.3723e-15
0.000204793 2.2829e-15
0.000360689 2.57433e-15
0.00070853 2.19963e-15
EOD
$d6 << EOD
1.6087e-05 0.00435905
2.4364e-05 6.447e-05
3.95359e-05 2.02051e-07
6.57885e-05 7.69565e-11
0.000119252 3.00655e-13
0.000221827 2.33147e-15
0.000423951 1.93595e-15
0.0008009 1.39472e-15
EOD
$d7 << EOD
2.13999e-05 0.000432363
3.03907e-05 4.43631e-06
4.75322e-05 4.5384e-09
8.00194e-05 2.90545e-13
0.000140576 3.51802e-15
0.000258414 3.62904e-15
0.000479382 3.98293e-15
EOD
$d8 << EOD
2.12113e-05 3.81393e-05
3.11347e-05 2.32078e-07
4.93562e-05 9.3032e-11
8.13929e-05 2.76862e-15
0.000138928 1.65146e-15
0.000252125 2.19963e-15
0.000493708 1.94289e-15
EOD
$d9 << EOD
4.24707e-06 0.00685218
7.17378e-06 0.000292075
1.29951e-05 3.56054e-05
2.46364e-05 2.74557e-06
4.77824e-05 1.87248e-07
9.41677e-05 1.21811e-08
0.000186581 7.76065e-10
0.000371796 4.89581e-11
0.000740157 3.04309e-12
0.00148338 2.38393e-13
EOD
$d10 << EOD
8.38973e-06 0.00243702
1.16771e-05 8.16875e-05
1.41948e-05 9.80852e-06
1.93339e-05 8.85669e-07
2.66393e-05 9.71446e-08
3.84916e-05 9.59725e-09
5.6815e-05 9.53991e-10
8.5235e-05 9.74365e-11
0.000130338 9.44257e-12
0.000199271 9.10119e-13
0.000312489 1.66311e-13
EOD
$d11 << EOD
1.11786e-05 0.00265856
1.31971e-05 0.000307132
1.60968e-05 3.03238e-05
1.88958e-05 1.37321e-06
2.30013e-05 1.06287e-07
2.7037e-05 1.15452e-08
3.32895e-05 1.03606e-09
4.2304e-05 9.03255e-11
5.02935e-05 7.78935e-12
6.41394e-05 1.34801e-12
8.21768e-05 1.64209e-13
EOD
$d12 << EOD
7.68732e-05 2.16581
0.000108707 2.16966
0.000146542 2.16942
0.000203013 2.16948
0.000264064 2.16948
0.000387441 2.16948
0.000550359 2.16948
0.000751278 2.16948
0.00107397 2.16948
EOD
$d13 << EOD
6.70617e-05 2.16506
9.37319e-05 2.16958
0.000137152 2.16946
0.000174753 2.16947
0.00026761 2.16948
0.000327148 2.16948
0.000364739 2.16948
0.000473846 2.16948
0.000627596 2.16948
EOD
set terminal pngcairo size 1200,800 font ',11'
set output 'energy_exact_double_pendulum_T1.5.png'
set title 'work-precision: energy_exact_double_pendulum_T1.5 (final-state error, max norm, vs quad-precision reference)' noenhanced
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel 'CPU time per run [s]'
set ylabel 'final error'
set grid
set key outside right top noenhanced
plot $d0 using 1:2 with linespoints title 'tfem cG(1) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#e41a1c', \
     $d1 using 1:2 with linespoints title 'tfem cG(2) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#ff7f00', \
     $d2 using 1:2 with linespoints title 'tfem cG(3) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#a65628', \
     $d3 using 1:2 with linespoints title 'tfem cG(4) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#984ea3', \
     $d4 using 1:2 with linespoints title 'tfem cG(5) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#377eb8', \
     $d5 using 1:2 with linespoints title 'tfem cG(6) discrete-gradient' lw 2 dt 1 pt 7 lc rgb '#4daf4a', \
     $d6 using 1:2 with linespoints title 'tfem cG(4) discrete-gradient SIMD stages' lw 2 dt 1 pt 7 lc rgb '#000000', \
     $d7 using 1:2 with linespoints title 'tfem cG(5) discrete-gradient SIMD stages' lw 2 dt 1 pt 7 lc rgb '#f781bf', \
     $d8 using 1:2 with linespoints title 'tfem cG(6) discrete-gradient SIMD stages' lw 2 dt 1 pt 7 lc rgb '#999999', \
     $d9 using 1:2 with linespoints title 'odeint rk4' lw 2 dt 2 pt 6 lc rgb '#1b9e77', \
     $d10 using 1:2 with linespoints title 'odeint dopri5' lw 2 dt 2 pt 6 lc rgb '#d95f02', \
     $d11 using 1:2 with linespoints title 'odeint rkf78' lw 2 dt 2 pt 6 lc rgb '#7570b3', \
     $d12 using 1:2 with linespoints title 'cvode BDF' lw 2 dt 2 pt 6 lc rgb '#e7298a', \
     $d13 using 1:2 with linespoints title 'cvode Adams' lw 2 dt 2 pt 6 lc rgb '#66a61e'
