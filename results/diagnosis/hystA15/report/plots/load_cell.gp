set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'
set output '/work/runs/diag6/hystA15.diag/report/plots/load_cell.svg'
set datafile separator ','
set grid
set key outside right top
data = '/work/runs/diag6/hystA15.diag/report/plots/load_cell.dat'
set xlabel 'time since the gate opened, s'
set ylabel 'discharged mass, kg'
set key left top
plot data index 0 using 2:3 with lines lw 2 title 'recording', data index 1 using 2:3 with lines title 'baseline', data index 2 using 2:3 with lines title 'fitted'