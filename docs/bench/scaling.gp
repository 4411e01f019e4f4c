$s0 << EOD
4 225.539
8 274.158
16 376.515
32 683.953
64 1468.72
128 2796.95
256 60283
EOD
$s1 << EOD
4 243.205
8 528.582
16 1296.39
32 6704.58
64 26611.1
128 179926
256 1.62983e+06
EOD
$s2 << EOD
4 213.109
8 548.443
16 1620.67
32 8618.43
64 39423.4
128 301631
256 2.78612e+06
EOD
$s3 << EOD
4 272.225
8 349.278
16 476.8
32 798.107
64 1520.96
128 2977.32
256 58984.2
EOD
$s4 << EOD
18 412.799
36 1099.43
60 3872.75
120 17365.7
EOD
$s5 << EOD
18 3184.37
36 10037.2
60 28189.8
120 137059
EOD
$s6 << EOD
18 4536.16
36 15052.1
60 42353.5
120 223554
EOD
$s7 << EOD
18 422.271
36 1174.78
60 3884.61
120 17330.5
EOD
$g_fpu << EOD
4 0.01668
8 0.0214886
16 0.0327156
32 0.0713203
64 0.236452
128 2.71925
256 38.0639
EOD
$c_fpu << EOD
4 9.14195
8 16.507
16 27.1531
32 12.1423
64 15.7644
128 51.7741
256 50.1995
EOD
$g_nbody << EOD
18 0.0205498
36 0.0799734
60 0.200951
120 1.76707
EOD
$c_nbody << EOD
18 5.48145
36 5.9546
60 9.05574
120 42.5694
EOD
set terminal pngcairo size 1400,600 font ',11'
set output 'scaling.png'
set multiplot layout 1,2 title 'tfem bench --only scaling: cG(2) gauss:2, form auto, FPU chain (h = 0.01) and N-body (h = 10 d)' noenhanced
set logscale xy
set grid
set key bottom right noenhanced
set xlabel 'state size n = 2 x degrees of freedom'
set ylabel 'CPU time per step [ns]'
set title 'cost per step'
plot $s0 using 1:2 with linespoints title 'fpu fixed-point' lw 2 pt 7 dt 1 lc rgb '#e41a1c', \
     $s1 using 1:2 with linespoints title 'fpu simplified-newton' lw 2 pt 7 dt 1 lc rgb '#ff7f00', \
     $s2 using 1:2 with linespoints title 'fpu newton' lw 2 pt 7 dt 1 lc rgb '#377eb8', \
     $s3 using 1:2 with linespoints title 'fpu auto' lw 2 pt 7 dt 1 lc rgb '#4daf4a', \
     $s4 using 1:2 with linespoints title 'nbody fixed-point' lw 2 pt 5 dt 2 lc rgb '#e41a1c', \
     $s5 using 1:2 with linespoints title 'nbody simplified-newton' lw 2 pt 5 dt 2 lc rgb '#ff7f00', \
     $s6 using 1:2 with linespoints title 'nbody newton' lw 2 pt 5 dt 2 lc rgb '#377eb8', \
     $s7 using 1:2 with linespoints title 'nbody auto' lw 2 pt 5 dt 2 lc rgb '#4daf4a'
set ylabel 'wall time [s]'
set title 'generation and compilation'
plot $g_fpu using 1:2 with linespoints title 'fpu tfem gen' lw 2 lc rgb '#984ea3' pt 7 dt 1, \
     $c_fpu using 1:2 with linespoints title 'fpu compile (c++ -O3 -march=native -ffp-contract=off)' lw 2 lc rgb '#a65628' pt 7 dt 1, \
     $g_nbody using 1:2 with linespoints title 'nbody tfem gen' lw 2 lc rgb '#984ea3' pt 5 dt 2, \
     $c_nbody using 1:2 with linespoints title 'nbody compile (c++ -O3 -march=native -ffp-contract=off)' lw 2 lc rgb '#a65628' pt 5 dt 2
unset multiplot
