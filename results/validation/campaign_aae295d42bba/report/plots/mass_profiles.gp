set terminal svg size 760,420 dynamic enhanced font 'sans,12' background rgb 'white'
set output '/work/runs/validation_v2/report/plots/mass_profiles.svg'
set datafile separator ','
set grid
set key outside right top
data = '/work/runs/validation_v2/report/plots/mass_profiles.dat'
set xlabel 'time since the gate opened [s]'
set ylabel 'discharged mass [kg]'
plot data index 0 using 1:2 with lines lw 1.5 lc 1 title 'soy20_d40', data index 1 using 1:2 with lines lw 1.5 lc 1 notitle, data index 2 using 1:2 with lines lw 1.5 lc 1 notitle, data index 3 using 1:2 with lines lw 1.5 lc 2 title 'soy20_d50', data index 4 using 1:2 with lines lw 1.5 lc 2 notitle, data index 5 using 1:2 with lines lw 1.5 lc 2 notitle, data index 6 using 1:2 with lines lw 1.5 lc 3 title 'soy20_d60', data index 7 using 1:2 with lines lw 1.5 lc 3 notitle, data index 8 using 1:2 with lines lw 1.5 lc 3 notitle, data index 9 using 1:2 with lines lw 1.5 lc 4 title 'soy40_d40', data index 10 using 1:2 with lines lw 1.5 lc 4 notitle, data index 11 using 1:2 with lines lw 1.5 lc 4 notitle, data index 12 using 1:2 with lines lw 1.5 lc 5 title 'soy40_d50', data index 13 using 1:2 with lines lw 1.5 lc 5 notitle, data index 14 using 1:2 with lines lw 1.5 lc 5 notitle, data index 15 using 1:2 with lines lw 1.5 lc 6 title 'soy40_d60', data index 16 using 1:2 with lines lw 1.5 lc 6 notitle, data index 17 using 1:2 with lines lw 1.5 lc 6 notitle
