set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'
set output '/work/runs/full60/run/report/plots/sensors.svg'
set datafile separator ','
set grid
set key outside right top
data = '/work/runs/full60/run/report/plots/sensors.dat'
set xlabel 'simulated time [s]'
set ylabel 'mean normal wall pressure [Pa]'
set arrow from 2.77924, graph 0 to 2.77924, graph 1 nohead dt 2 lc rgb 'gray40'
set label 'gate opens' at 2.77924, graph 0.95 offset 0.5,0 textcolor rgb 'gray40'
plot data using 1:2 with lines title 'A (z 0.0321 m)', data using 1:3 with lines title 'B (z 0.0833 m)', data using 1:4 with lines title 'C (z 0.164 m)', data using 1:5 with lines title 'D (z 0.264 m)', data using 1:6 with lines title 'E (z 0.364 m)'
