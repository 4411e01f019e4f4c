$d0 << EOD
7.39117e-05 0.0403547
0.000255957 0.00260417
0.000832072 0.000163078
0.00285213 1.01936e-05
0.0103265 6.37104e-07
0.0382314 3.9819e-08
0.145015 2.48869e-09
EOD
$d1 << EOD
3.76431e-05 0.000139535
5.95973e-05 9.1133e-05
9.90124e-05 5.74673e-06
0.000172451 3.59684e-07
0.000304673 2.24882e-08
0.000544247 1.40564e-09
0.00101385 8.78571e-11
0.00190531 5.49272e-12
0.00358928 3.46494e-13
EOD
$d2 << EOD
3.08278e-05 0.00287735
4.51689e-05 7.75642e-05
6.95479e-05 9.77197e-08
0.000114952 1.79333e-09
0.00019766 2.81263e-11
0.0003503 4.36873e-13
0.000614536 4.85723e-15
0.00113802 5.80092e-15
EOD
$d3 << EOD
2.68255e-05 0.00435905
3.89872e-05 6.447e-05
6.02131e-05 2.02051e-07
9.64475e-05 7.69601e-11
0.000161537 3.00947e-13
0.00027694 2.05391e-15
0.000474967 2.40086e-15
0.000853925 2.04697e-15
EOD
$d4 << EOD
3.16516e-05 0.000432363
4.48396e-05 4.43631e-06
6.62034e-05 4.5384e-09
0.000106435 2.90601e-13
0.000172338 4.02456e-15
0.000289174 3.95517e-15
0.000492562 3.60822e-15
EOD
$d5 << EOD
3.46978e-05 3.81393e-05
4.94839e-05 2.32078e-07
7.36753e-05 9.30288e-11
0.000114381 1.15186e-15
0.00017977 1.55431e-15
0.000291135 2.22738e-15
0.000529912 2.01922e-15
EOD
$d6 << EOD
1.78498e-05 0.00435905
2.64044e-05 6.447e-05
4.15224e-05 2.02051e-07
6.6914e-05 7.69577e-11
0.000115834 3.02071e-13
0.000205266 2.27596e-15
0.000366735 2.32453e-15
0.000674778 2.22045e-15
EOD
$d7 << EOD
2.15659e-05 0.000432363
3.04199e-05 4.43631e-06
4.57961e-05 4.5384e-09
7.50198e-05 2.90767e-13
0.00012677 4.12864e-15
0.000218035 3.57353e-15
0.000383413 3.45557e-15
EOD
$d8 << EOD
2.14336e-05 3.81393e-05
3.08509e-05 2.32078e-07
4.69587e-05 9.30296e-11
7.56761e-05 2.83107e-15
0.000124188 1.79717e-15
0.0002095 1.47105e-15
0.00038663 2.36616e-15
EOD
$d9 << EOD
4.19427e-06 0.00685218
7.0904e-06 0.000292075
1.29418e-05 3.56054e-05
2.44798e-05 2.74557e-06
4.7641e-05 1.87248e-07
9.41551e-05 1.21811e-08
0.000186201 7.76065e-10
0.000372027 4.89581e-11
0.000741315 3.04309e-12
0.00148403 2.38393e-13
EOD
$d10 << EOD
8.39346e-06 0.00243702
1.16319e-05 8.16875e-05
1.41545e-05 9.80852e-06
1.91659e-05 8.85669e-07
2.66287e-05 9.71446e-08
3.84816e-05 9.59725e-09
5.65733e-05 9.53991e-10
8.48006e-05 9.74365e-11
0.000130142 9.44257e-12
0.000198843 9.10119e-13
0.000311582 1.66311e-13
EOD
$d11 << EOD
1.10822e-05 0.00265856
1.31352e-05 0.000307132
1.59106e-05 3.03238e-05
1.88344e-05 1.37321e-06
2.30344e-05 1.06287e-07
2.71138e-05 1.15452e-08
3.33281e-05 1.03606e-09
4.23176e-05 9.03255e-11
5.03985e-05 7.78935e-12
6.43125e-05 1.34801e-12
8.21186e-05 1.64209e-13
EOD
$d12 << EOD
7.58303e-05 2.16581
0.000107483 2.16966
0.000144794 2.16942
0.000201079 2.16948
0.000261261 2.16948
0.000383397 2.16948
0.000541759 2.16948
0.000743458 2.16948
0.00106009 2.16948
EOD
$d13 << EOD
6.65991e-05 2.16506
9.2706e-05 2.16958
0.000135874 2.16946
0.000172953 2.16947
0.000265256 2.16948
0.000324354 2.16948
0.000362235 2.16948
0.000470243 2.16948
0.00062245 2.16948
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
