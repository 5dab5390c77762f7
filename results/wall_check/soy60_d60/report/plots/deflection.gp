set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'
set output '/work/runs/full60/run/report/plots/deflection.svg'
set datafile separator ','
set grid
set key outside right top
data = '/work/runs/full60/run/report/plots/deflection.dat'
set xlabel 'height of the midsurface point [m]'
set ylabel 'normal deflection [m]'
plot data index 0 using 1:2 with lines lw 2 title 'fill', data index 1 using 1:2 with lines lw 2 title 'discharge-mean', data index 2 using 1:2 with lines lw 2 title 'discharge-peak', data index 3 using 1:2 with lines lw 2 dt 2 title 'en1991-filling', data index 4 using 1:2 with lines lw 2 dt 2 title 'en1991-discharge'
