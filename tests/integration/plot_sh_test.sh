#!/bin/bash
# deploy/plot.sh (with --compare) and deploy/plot-trim.sh as a user runs them, on short Bo 105
# runs of heliflex-sim: every PNG they name is written and is a PNG; bad arguments exit 2 with
# the usage or the folder named. Needs gnuplot (deploy/setup.sh). Usage: plot_sh_test.sh SOURCE_DIR
set -euo pipefail
src="$1"
work="$(mktemp -d /tmp/heliflex-plot-sh-test.XXXXXX)"
trap 'rm -rf "$work"' EXIT
sim="$src/build/bin/heliflex-sim"
for v in none curvature; do
  cat >"$work/$v.yaml" <<YAML
system: bo105
aircraft: bo105.yaml
flight: {speed_kt: 0, altitude_m: 100}
fidelity: {modes_per_dof: 2, elements: 10, wake_distortion: $v}
run: {dt_s: 0.002, duration_s: 0.3}
controls: {trim: {theta0_deg: 8, theta0tr_deg: 8},
           inputs: [{control: theta1c, shape: pulse, start_s: 0.05, width_s: 0.1, amplitude_deg: 1}]}
YAML
  "$sim" --scenario "$work/$v.yaml" --out "$work/$v" >"$work/$v.log" 2>&1 ||
    { echo "heliflex-sim $v failed"; cat "$work/$v.log"; exit 1; }
done
is_png() { [ -s "$1" ] && [ "$(head -c 4 "$1" | tail -c 3)" = "PNG" ]; }
# An HDF5 recording: plot.sh converts it to CSV first (the same files as a CSV recording).
"$sim" --scenario "$work/none.yaml" --out "$work/h5" --format hdf5 >"$work/h5.log" 2>&1 ||
  { echo "heliflex-sim --format hdf5 failed"; cat "$work/h5.log"; exit 1; }
"$src/deploy/plot.sh" "$work/h5" >/dev/null
is_png "$work/h5/rates.png" || { echo "plot.sh of an HDF5 recording: no rates.png"; exit 1; }
cmp -s "$work/h5/rotor_loads.csv" "$work/none/rotor_loads.csv" || { echo "converted rotor_loads.csv differs"; exit 1; }
listed="$("$src/deploy/plot.sh" "$work/curvature" --compare "$work/none")"
for f in rates attitude rotor blade_loads rates_compare; do
  grep -qx "$work/curvature/$f.png" <<<"$listed" || { echo "plot.sh did not list $f.png: $listed"; exit 1; }
  is_png "$work/curvature/$f.png" || { echo "$f.png is not a PNG"; exit 1; }
done
"$src/deploy/plot.sh" "$work/none" >/dev/null
[ -e "$work/none/rates_compare.png" ] && { echo "rates_compare.png without --compare"; exit 1; }
is_png "$work/none/rates.png" || { echo "rates.png (no --compare) is not a PNG"; exit 1; }
expect_2() {  # expect_2 WORD CMD...: exits 2 and its message has WORD
  local rc=0
  "$@" >"$work/bad.log" 2>&1 || rc=$?
  [ "$rc" = 2 ] && grep -q -- "$word" "$work/bad.log" ||
    { echo "'$*' gave $rc, wanted 2 naming '$word':"; cat "$work/bad.log"; exit 1; }
}
word="not a run folder" expect_2 "$src/deploy/plot.sh" "$work"
word="usage" expect_2 "$src/deploy/plot.sh" "$work/none" --compare
word="usage" expect_2 "$src/deploy/plot.sh" "$work/none" --other "$work/curvature"
word="--compare needs two run folders" expect_2 "$src/deploy/plot.sh" "$work/none" --compare "$work"
word="no trim_sweep.csv" expect_2 "$src/deploy/plot-trim.sh" "$work/none"
cat >"$work/sweep.yaml" <<'YAML'
system: bo105
aircraft: bo105.yaml
flight: {speed_kt: 0, altitude_m: 500}
fidelity: {modes_per_dof: 2, elements: 10, modal_damping: 0.05}
trim: {type: free_flight}
run: {dt_s: 0.002, duration_s: 0.1}
YAML
"$sim" --scenario "$work/sweep.yaml" --trim-sweep 0:40:40 --out "$work/sweep" >"$work/sweep.log" 2>&1 ||
  { echo "trim sweep failed"; tail -20 "$work/sweep.log"; exit 1; }
"$src/deploy/plot-trim.sh" "$work/sweep" >/dev/null
is_png "$work/sweep/trim_sweep.png" || { echo "trim_sweep.png is not a PNG"; exit 1; }
echo "deploy/plot.sh, --compare and deploy/plot-trim.sh: ok"
