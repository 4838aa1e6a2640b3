# gso's figure style: every figure gso draws (Figs. 2-4, the Barrel's phi, the sweep plots) starts with this
# text, once per output (PNG, SVG, PDF). It is built into gso (src/experiment/CMakeLists.txt) and copied at the
# top of each figure's .gp script, so a script reruns on its own; edit it here to restyle every figure.
set encoding utf8
set termoption enhanced

# Axes fitted to the data: no range runs on to the next round tic, with a 4 % margin above and below.
set autoscale fix
set offsets graph 0, graph 0, graph 0.04, graph 0.04
set tics out scale 0.6
set border lw 0.8
set grid xtics ytics lc rgb '#e3e3e3' lw 0.8 dt 1
set mxtics

# Keys never sit on data: outside the plot, above it, in one row, without a box.
set key outside top center horizontal nobox samplen 2.5 spacing 1.1

# Line types: 1 the guided run / first curve, 2 the unguided / second, 3-5, 8 and 9 further curves, 6 a
# secondary quantity drawn on the right axis (the roll rate), 7 the rotation angle phi.
set linetype 1 lc rgb '#c0392b' lw 1.2 pt 13 ps 1.2 dt 1
set linetype 2 lc rgb '#2c3e50' lw 1.2 pt 3 ps 1.2 dt 2
set linetype 3 lc rgb '#1f8a4c' lw 1.2 pt 7 ps 1.0 dt 1
set linetype 4 lc rgb '#2e86c1' lw 1.2 pt 5 ps 1.0 dt 1
set linetype 5 lc rgb '#d68910' lw 1.2 pt 9 ps 1.0 dt 1
set linetype 6 lc rgb '#8c8c8c' lw 1.0 pt 1 ps 1.0 dt 3
set linetype 7 lc rgb '#000000' lw 2.0 pt 1 ps 1.0 dt 1
set linetype 8 lc rgb '#8e44ad' lw 1.2 pt 11 ps 1.0 dt 1
set linetype 9 lc rgb '#16a085' lw 1.2 pt 15 ps 1.0 dt 1

