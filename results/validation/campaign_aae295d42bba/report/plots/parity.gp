set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'
set output '/work/runs/validation_v2/report/plots/parity.svg'
set datafile separator ','
set grid
set key outside right top
data = '/work/runs/validation_v2/report/plots/parity.dat'
set xlabel 'measured flow rate [kg/s]'
set ylabel 'simulated flow rate [kg/s]'
set size square
set xrange [0:1.3225]
set yrange [0:1.3225]
set key inside left top
plot x with lines lc rgb 'black' title 'parity', 1.1*x with lines dt 2 lc rgb 'gray50' title '+-10 %', 0.9*x with lines dt 2 lc rgb 'gray50' notitle, data using 1:($4==12?$2:1/0):3 with yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' title '12 %', data using 1:($4!=12?$2:1/0):3 with yerrorbars pt 5 ps 1.2 lc rgb '#d62728' title 'wetter', data using 1:2:(sprintf('%d/%d', $4, $5)) with labels offset 2.5,0.6 font ',9' notitle
