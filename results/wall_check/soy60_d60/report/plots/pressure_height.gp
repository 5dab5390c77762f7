set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'
set output '/work/runs/full60/run/report/plots/pressure_height.svg'
set datafile separator ','
set grid
set key outside right top
data = '/work/runs/full60/run/report/plots/pressure_height.dat'
set xlabel 'normal wall pressure [Pa]'
set ylabel 'height above the orifice [m]'
set key inside right top
set arrow from graph 0, first 0.0642667 to graph 1, first 0.0642667 nohead dt 3 lc rgb 'gray40'
set label 'transition' at graph 0.02, first 0.0642667 offset 0,0.6 textcolor rgb 'gray40'
plot data using 2:1 with linespoints pt 7 ps 0.5 title 'fill', data using 3:1 with linespoints pt 7 ps 0.5 title 'discharge-mean', data using 4:1 with linespoints pt 7 ps 0.5 title 'discharge-peak', data using 5:1 with lines dt 2 lw 2 title 'en1991-filling', data using 6:1 with lines dt 2 lw 2 title 'en1991-discharge'
