#!/usr/bin/env bash
# Plots a run folder (written by deploy/run.sh or heliflex-sim) to PNG files beside its CSVs:
#   rates.png (body rates), attitude.png (Euler angles), rotor.png (thrust and power),
#   blade_loads.png (blade 1 flap, lag and torsion moments at the stations over the last
#   revolution, against azimuth). Needs gnuplot (deploy/setup.sh installs gnuplot-nox).
#   With --compare OTHER_RUN_FOLDER also rates_compare.png: the body rates of both runs, the
#   other dashed (for example the same scenario with and without wake curvature).
#   deploy/plot.sh RUN_FOLDER [--compare OTHER_RUN_FOLDER]
# A folder recorded with --format hdf5 is first converted to CSV beside recording.h5
# (heliflex-report --to-csv).
set -euo pipefail
usage="usage: deploy/plot.sh RUN_FOLDER [--compare OTHER_RUN_FOLDER]"
dir="${1:?$usage}"
other=""
if [ $# -gt 1 ]; then
  [ "$2" = "--compare" ] && [ $# -eq 3 ] || { echo "deploy/plot.sh: $usage" >&2; exit 2; }
  other="$3"
fi
# An HDF5 recording (--format hdf5) is converted to the CSV files beside it first.
if [ ! -f "$dir/rotor_loads.csv" ] && [ -f "$dir/recording.h5" ]; then
  report="$(cd "$(dirname "$0")/.." && pwd)/build/bin/heliflex-report"
  [ -x "$report" ] || report="$(command -v heliflex-report || true)"
  [ -n "$report" ] || { echo "deploy/plot.sh: heliflex-report not found (to convert $dir/recording.h5)" >&2; exit 2; }
  "$report" "$dir" --to-csv "$dir" || exit 2
fi
[ -f "$dir/rotor_loads.csv" ] || { echo "deploy/plot.sh: $dir has no rotor_loads.csv (not a run folder)" >&2; exit 2; }
if [ -n "$other" ]; then
  [ -f "$other/airframe_state.csv" ] && [ -f "$dir/airframe_state.csv" ] ||
    { echo "deploy/plot.sh: --compare needs two run folders with airframe_state.csv ($dir, $other)" >&2; exit 2; }
  other="$(cd "$other" && pwd)"
fi
command -v gnuplot >/dev/null || { echo "deploy/plot.sh: gnuplot not found (run deploy/setup.sh)" >&2; exit 2; }
cd "$dir"
# gnuplot with the settings every figure shares, the figure's commands from stdin.
plot() {
  { printf '%s\n' "set datafile separator ','" \
      "set terminal pngcairo size 1000,600 enhanced font 'Sans,11'" "set grid" \
      "set key outside right"; cat; } | gnuplot
}
# A wind-tunnel run (rotor alone) has no airframe motion to plot.
if [ -f airframe_state.csv ] && [ "$(wc -l < airframe_state.csv)" -gt 2 ]; then
plot <<'GP'
set xlabel 'time (s)'
set output 'rates.png'
set title 'Body rates'
set ylabel 'deg/s'
plot 'airframe_state.csv' skip 1 using 2:($9*57.2958) with lines lw 2 title 'p', \
     '' skip 1 using 2:($10*57.2958) with lines lw 2 title 'q', \
     '' skip 1 using 2:($11*57.2958) with lines lw 2 title 'r'
set output 'attitude.png'
set title 'Attitude'
set ylabel 'deg'
plot 'airframe_state.csv' skip 1 using 2:($16*57.2958) with lines lw 2 title 'roll {/Symbol f}', \
     '' skip 1 using 2:($17*57.2958) with lines lw 2 title 'pitch {/Symbol q}', \
     '' skip 1 using 2:($18*57.2958) with lines lw 2 title 'yaw {/Symbol y}'
GP
fi
plot <<'GP'
set xlabel 'time (s)'
set output 'rotor.png'
set title 'Main rotor'
set ylabel 'thrust (kN)'
set y2label 'power (kW)'
set y2tics
plot 'rotor_loads.csv' skip 1 using 2:($15/1000) with lines lw 2 title 'thrust', \
     '' skip 1 using 2:($17/1000) axes x1y2 with lines lw 2 title 'power'
GP
if [ "$(wc -l < blade_loads.csv)" -gt 2 ]; then
  # Last revolution of blade 1 (azimuth wraps at 2 pi).
  awk -F, 'NR>1 && $3==1' blade_loads.csv > .blade1.csv
  n=$(wc -l < .blade1.csv)
  tail -n "$(awk -v n="$n" 'BEGIN{print (n>75)?75:n}')" .blade1.csv > .blade1_rev.csv
  plot <<'GP'
set output 'blade_loads.png'
set title 'Blade 1 structural moments over the last revolution'
set xlabel 'azimuth (deg)'
set ylabel 'N m'
plot '.blade1_rev.csv' using ($4*57.2958):6 with points pt 7 ps 0.6 title 'flap, station 1', \
     '' using ($4*57.2958):10 with points pt 7 ps 0.6 title 'flap, station 2', \
     '' using ($4*57.2958):7 with points pt 5 ps 0.6 title 'lag, station 1', \
     '' using ($4*57.2958):8 with points pt 9 ps 0.6 title 'torsion, station 1'
GP
  rm -f .blade1.csv .blade1_rev.csv
fi
if [ -n "$other" ]; then
  this_name="$(basename "$PWD")" other_name="$(basename "$other")"
  plot <<GP
set xlabel 'time (s)'
set termoption noenhanced
set output 'rates_compare.png'
set title 'Body rates: $this_name (solid) and $other_name (dashed)'
set ylabel 'deg/s'
plot 'airframe_state.csv' skip 1 using 2:(\$9*57.2958) with lines lw 2 lc 1 title 'p, $this_name', \\
     '' skip 1 using 2:(\$10*57.2958) with lines lw 2 lc 2 title 'q, $this_name', \\
     '' skip 1 using 2:(\$11*57.2958) with lines lw 2 lc 3 title 'r, $this_name', \\
     '$other/airframe_state.csv' skip 1 using 2:(\$9*57.2958) with lines lw 2 dt 2 lc 1 title 'p, $other_name', \\
     '' skip 1 using 2:(\$10*57.2958) with lines lw 2 dt 2 lc 2 title 'q, $other_name', \\
     '' skip 1 using 2:(\$11*57.2958) with lines lw 2 dt 2 lc 3 title 'r, $other_name'
GP
fi
ls -1 "$PWD"/*.png
