set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'
set output '/work/runs/full60/run/report/plots/mass_profile.svg'
set datafile separator ','
set grid
set key outside right top
data = '/work/runs/full60/run/report/plots/mass_profile.dat'
set xlabel 'time since the gate opened [s]'
set ylabel 'discharged mass [kg]'
set key inside left top
plot data using 1:2 with lines lw 2 title 'load cell (flow rate 0.4987 kg/s)'
