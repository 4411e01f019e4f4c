$d0 << EOD
0.0109305 6.3389
0.0215999 0.316505
0.044703 0.018436
0.0959255 0.000792389
0.205789 3.41364e-05
0.403516 1.65457e-06
0.828659 9.71532e-07
EOD
$d1 << EOD
0.00643735 1.40355
0.00997535 0.0121041
0.01729 0.000132135
0.0300887 3.10802e-06
0.052806 1.5176e-07
0.0856313 2.64576e-07
0.14732 1.64778e-07
0.255401 2.48818e-07
0.450336 4.87026e-07
EOD
$d2 << EOD
0.00570527 0.280223
0.00675342 0.00158282
0.0100897 1.15797e-05
0.0156236 2.82706e-06
0.0237461 2.80126e-05
0.0354599 2.46824e-06
0.0541418 1.98935e-07
0.0824206 7.11464e-08
0.135806 1.08036e-07
EOD
$d3 << EOD
0.00529624 7.7209e-05
0.00673018 5.26569e-05
0.00740605 6.91493e-05
0.00900174 7.32199e-05
0.0117656 5.39253e-05
0.0158005 8.8857e-06
0.0222381 2.08899e-06
EOD
$d4 << EOD
0.00040955 14.1492
0.00097144 14.1294
0.00157204 9.06583
0.00268569 0.115416
0.00478427 0.00091434
0.00901824 4.08376e-06
EOD
$d5 << EOD
0.000773032 13.1336
0.00123549 9.41666
0.00205978 0.00823488
0.00356885 6.7716e-05
0.00630136 4.64981e-06
0.0110859 6.24146e-05
EOD
$d6 << EOD
0.070465 10.5564
0.198494 4.14058
0.570535 0.472121
1.65946 0.047278
EOD
$d7 << EOD
0.0011738 14.1523
0.00134286 14.0858
0.0018974 13.4882
0.00241406 11.3737
0.00344004 6.54478
0.00487737 1.23019
0.00680992 0.149978
0.010105 0.0164305
0.0151596 0.00176784
0.0231908 0.000179126
EOD
$d8 << EOD
0.000618974 11.2108
0.00135966 14.1622
0.0012432 14.1743
0.00137969 14.1139
0.00164232 13.7228
0.00204534 10.7266
0.00261634 3.78008
0.00333632 0.316233
0.00422195 0.00867053
0.00474728 8.45211e-05
0.00624159 1.85759e-05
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
