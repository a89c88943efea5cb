# gnuplot docs/plots/line.gnuplot  (from the repository root) -> docs/plots/line_0.3m.png
set datafile separator ","
set terminal pngcairo size 1100,800 font "sans,10"
set output "docs/plots/line_0.3m.png"
set multiplot layout 2,2 title "star-kinematics line: 0.3 m from the ready pose, 1 mm steps"
set key outside right
set xlabel "t (s)"
set ylabel "joint position (rad)"
plot for [j=2:7] "docs/plots/line_0.3m.csv" using 1:j with lines title columnheader(j)
set ylabel "joint velocity (rad/s)"
plot for [j=8:13] "docs/plots/line_0.3m.csv" using 1:j with lines title columnheader(j)
set ylabel "tcp (m)"
plot for [j=14:16] "docs/plots/line_0.3m.csv" using 1:j with lines title columnheader(j)
set ylabel "deviation from the line (mm)"
plot "docs/plots/line_0.3m.csv" using 1:($17*1000) with lines title "deviation"
unset multiplot
