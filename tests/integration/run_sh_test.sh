#!/bin/bash
# deploy/run.sh as a user runs it, with its defaults, on the two-mass system in real time: the
# run ends ok, every process says where it was placed (rotor and airframe on the first CPU, the
# others on the rest) and the services of the paced run which priority they got (SCHED_FIFO as
# root, else the refusal); the resumed run, with --no-pin --no-realtime, neither; and
# the recordings equal heliflex-sim's (with --record and --format hdf5 passed to the monitor,
# converted back to CSV). This run puts the services on shared memory (HELIFLEX_TRANSPORT=shm,
# as run.sh's header says; the monitor stays on loopback UDP); the others use the default. It
# writes checkpoints (--checkpoint-every-s), and --resume RUN:STEP runs it again from one, in
# real time, into the same recordings from that step on. --restart-on-fault: the main job with
# its rotor killed mid-flight ends with heliflex-sim's recordings.
# Usage: run_sh_test.sh SOURCE_DIR DOMAIN
set -euo pipefail
# The defaults are what this tests (ctest turns them off for every other test).
unset HELIFLEX_PLACEMENT
src="$1"
domain="$2"
work="$(mktemp -d /tmp/heliflex-run-sh-test.XXXXXX)"
out=""
cleanup() {
  # A failed part must not leave processes on this test's domain behind for the next run.
  pkill -KILL -f "heliflex-[a-z]* --domain $domain( |$)" 2>/dev/null || true
  [ -n "$out" ] && rm -rf $out
  rm -rf "$work"
}
trap cleanup EXIT
# The last lines of every log of run folder $1 (for a failure's message).
show_logs() {
  for f in "$1"/logs/*.log; do
    echo "--- $f"
    tail -20 "$f"
  done
}
cat >"$work/s.yaml" <<'YAML'
system: verification_two_mass
run: {dt_s: 0.001, duration_s: 0.5, pacing: real_time}
verification: {mass1_kg: 1, mass2_kg: 2, stiffness_n_m: 400, x2_m: 0.05}
controls: {inputs: [{control: aux0, shape: step, start_s: 0, amplitude: 10}]}
YAML
out="$(HELIFLEX_NO_BUILD=1 HELIFLEX_TRANSPORT=shm timeout 120 "$src/deploy/run.sh" "$work/s.yaml" \
  --domain "$domain" --record rotor_loads=every:5 --format hdf5 \
  --checkpoint-every-s 0.1 2>"$work/run.log" | tail -1)"
grep -q '"status": "ok"' "$out/report.json" || { echo "run failed:"; cat "$out/report.json"; tail -20 "$work/run.log"; show_logs "$out"; exit 1; }
for svc in rotor airframe controls supervisor; do
  grep -q "DDS domain $domain: shared memory and loopback UDP" "$out/logs/$svc.log" ||
    { echo "HELIFLEX_TRANSPORT=shm: $svc is not on shared memory"; cat "$out/logs/$svc.log"; exit 1; }
done
grep -q "DDS domain $domain: loopback UDP" "$out/logs/monitor.log" ||
  { echo "the monitor is not on loopback UDP"; cat "$out/logs/monitor.log"; exit 1; }
grep -q '"lateness_ms"' "$out/report.json" || { echo "no lateness_ms in report.json"; exit 1; }
read -r ncpu first rest < <(python3 -c "import os; c = sorted(os.sched_getaffinity(0)); print(len(c), c[0], c[1] if len(c) == 2 else '%d-%d' % (c[1], c[-1]) if len(c) > 2 else '-')")
for svc in rotor airframe controls supervisor monitor; do
  if [ "$ncpu" -ge 2 ]; then
    want="placement: on CPU $rest (the critical path on $first"
    case "$svc" in rotor|airframe) want="placement: on CPU $first (the step's critical path, the rest on $rest;" ;; esac
    grep -qF "$want" "$out/logs/$svc.log" || { echo "$svc: no line '$want'"; cat "$out/logs/$svc.log"; exit 1; }
  fi
  [ "$svc" = monitor ] && continue
  prio=50; [ "$svc" = supervisor ] && prio=40
  if [ "$(id -u)" = 0 ]; then
    grep -q "real time: SCHED_FIFO $prio and memory locked (a paced run" "$out/logs/$svc.log" ||
      { echo "$svc: no SCHED_FIFO line"; cat "$out/logs/$svc.log"; exit 1; }
  else
    grep -q "refused" "$out/logs/$svc.log" || { echo "$svc: no refusal line"; exit 1; }
  fi
done
"$src/build/bin/heliflex-sim" --scenario "$work/s.yaml" --out "$work/sim" \
  --record rotor_loads=every:5 >/dev/null 2>&1
[ -f "$out/recording.h5" ] && [ ! -f "$out/rotor_loads.csv" ] || { echo "--format hdf5: no recording.h5"; ls "$out"; exit 1; }
"$src/build/bin/heliflex-report" "$out" --to-csv "$out" || { echo "heliflex-report --to-csv failed"; exit 1; }
[ "$(wc -l < "$out/rotor_loads.csv")" = 101 ] || { echo "--record rotor_loads=every:5: not 100 rows"; exit 1; }
for f in controls.csv airframe_state.csv rotor_loads.csv rotor_state.csv; do
  cmp -s "$out/$f" "$work/sim/$f" || { echo "$f differs from heliflex-sim"; exit 1; }
done
echo "deploy/run.sh, placed and at real-time priority by default: ok"

[ -f "$out/checkpoints/step-400.ckpt" ] || { echo "--checkpoint-every-s 0.1: no step-400.ckpt"; ls "$out/checkpoints"; exit 1; }
resumed="$(HELIFLEX_NO_BUILD=1 timeout 120 "$src/deploy/run.sh" --resume "$out:300" --domain "$domain" \
  --no-pin --no-realtime 2>"$work/resume.log" | tail -1)"
first="$out"
out="$out $resumed"
grep -q '"status": "ok"' "$resumed/report.json" || { echo "resumed run failed:"; cat "$resumed/report.json"; tail -20 "$work/resume.log"; show_logs "$resumed"; exit 1; }
grep -q '"step": 300' "$resumed/report.json" || { echo "report.json: no resumed_from step 300"; exit 1; }
if grep -l "placement: on\|SCHED_FIFO" "$resumed"/logs/*.log; then echo "--no-pin --no-realtime: placed all the same"; exit 1; fi
for f in controls.csv airframe_state.csv rotor_state.csv; do
  cmp -s <(awk -F, 'NR == 1 || $1 >= 300' "$work/sim/$f") "$resumed/$f" ||
    { echo "$f: the resumed run differs from step 300 on"; exit 1; }
done
# Refused by name: a folder without checkpoints, a step without one.
for bad in "$work" "$first:123"; do
  if HELIFLEX_NO_BUILD=1 "$src/deploy/run.sh" --resume "$bad" --domain "$domain" >/dev/null 2>"$work/bad.log"; then
    echo "--resume $bad: accepted"; exit 1
  fi
  grep -q "deploy/run.sh: --resume $bad" "$work/bad.log" || { echo "--resume $bad: no message"; cat "$work/bad.log"; exit 1; }
done
if HELIFLEX_NO_BUILD=1 "$src/deploy/run.sh" "$work/s.yaml" --resume "$first:300" --domain "$domain" >/dev/null 2>"$work/bad.log"; then
  echo "--resume with a scenario: accepted"; exit 1
fi
grep -q "give no SCENARIO" "$work/bad.log" || { echo "--resume with a scenario: no message"; cat "$work/bad.log"; exit 1; }
echo "deploy/run.sh --checkpoint-every-s, --resume RUN:STEP: ok"

# --restart-on-fault: kill -9 of the rotor mid-flight in the main job (free-flight trim,
# derivatives, 62 Peters-He states, Leishman-Beddoes, a doublet). run.sh starts the rotor again,
# it joins at the last checkpoint, the others roll back to it; every recording is heliflex-sim's.
# With --pin (the default, accepted) and --realtime: SCHED_FIFO. Flown in real time (4 s), so
# that the kill comes mid-flight (as fast as possible the flight takes about 0.4 s).
sed -e "s/^run: .*/run: {dt_s: 0.002, duration_s: 4, pacing: real_time}/" \
  "$src/deploy/scenarios/default.yaml" >"$work/main-rt.yaml"
grep -q "pacing: real_time" "$work/main-rt.yaml" || { echo "could not pace the main job"; exit 1; }
HELIFLEX_NO_BUILD=1 timeout 150 "$src/deploy/run.sh" "$work/main-rt.yaml" \
  --domain "$domain" --pin --realtime --checkpoint-every-s 0.5 --restart-on-fault 1 >"$work/restart.out" 2>"$work/restart.log" &
runsh=$!
killed=0
for _ in $(seq 1 1200); do
  sleep 0.1
  f="$(sed -n 's/.*output \(.*\)$/\1/p' "$work/restart.log" | head -1)"
  if [ -n "$f" ] && [ -f "$f/controls.csv" ] && [ "$(wc -l <"$f/controls.csv")" -gt 600 ]; then
    # Mid-flight, as root: each service's threads on SCHED_FIFO 50, but Fast DDS's busy-waiting
    # flow-controller threads one lower, 49 (thread_kinds.hpp says why).
    if [ "$(id -u)" = 0 ]; then
      for svc in rotor airframe controls; do
        pid="$(pgrep -f "heliflex-$svc --domain $domain" | head -1)"
        # /proc stat fields after the name: policy (1 = SCHED_FIFO) and real-time priority.
        sched="$(for t in /proc/"$pid"/task/*; do sed 's/.*) //' "$t/stat" | awk '{print $39 ":" $38}'; done)"
        at50="$(grep -c '^1:50$' <<<"$sched" || true)"
        at49="$(grep -c '^1:49$' <<<"$sched" || true)"
        all="$(wc -l <<<"$sched")"
        [ "$at50" -ge 3 ] && [ "$at49" -ge 1 ] && [ $((at50 + at49)) = "$all" ] ||
          { echo "$svc: threads (policy:priority) $(tr '\n' ' ' <<<"$sched"); want SCHED_FIFO 50, the flow controllers 49"; exit 1; }
      done
    fi
    pkill -9 -f "heliflex-rotor --domain $domain" && killed=1
    break
  fi
done
wait $runsh || true
restarted="$(tail -1 "$work/restart.out")"
out="$out $restarted"
[ "$killed" = 1 ] || { echo "--restart-on-fault: the rotor was not killed mid-run"; tail -20 "$work/restart.log"; exit 1; }
grep -q '"status": "ok"' "$restarted/report.json" || { echo "restarted run failed:"; cat "$restarted/report.json"; tail -20 "$work/restart.log"; show_logs "$restarted"; exit 1; }
grep -q "heliflex-rotor died (exit 137): starting it again" "$work/restart.log" || { echo "run.sh did not restart the rotor"; exit 1; }
if [ "$(id -u)" = 0 ]; then
  for svc in rotor airframe controls; do
    grep -q "real time: SCHED_FIFO 50 and memory locked (--realtime 50)" "$restarted/logs/$svc.log" ||
      { echo "--realtime: $svc not at SCHED_FIFO 50"; cat "$restarted/logs/$svc.log"; exit 1; }
  done
fi
python3 - "$restarted/report.json" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1]))
x = r["restarts"]
assert len(x) == 1 and x[0]["service"] == "rotor" and x[0]["rolled_back_to"] % 250 == 0 \
    and x[0]["step"] > x[0]["rolled_back_to"] and x[0]["lost_s"] > 0, x
PY
"$src/build/bin/heliflex-report" "$restarted" >"$work/summary.txt"
grep -q "rigid-body modes about the trim" "$work/summary.txt" && grep -q "period .* s, damping ratio" "$work/summary.txt" ||
  { echo "heliflex-report: no rigid-body modes"; cat "$work/summary.txt"; exit 1; }
# Pacing changes no recorded value: heliflex-sim flies the shipped scenario as fast as possible.
"$src/build/bin/heliflex-sim" --scenario "$src/deploy/scenarios/default.yaml" --out "$work/sim-main" >/dev/null 2>&1
for f in controls.csv airframe_state.csv rotor_loads.csv rotor_state.csv blade_loads.csv; do
  cmp -s "$restarted/$f" "$work/sim-main/$f" || { echo "$f: the restarted run differs from heliflex-sim"; exit 1; }
done
if HELIFLEX_NO_BUILD=1 "$src/deploy/run.sh" "$work/s.yaml" --restart-on-fault 1 --domain "$domain" >/dev/null 2>"$work/bad.log"; then
  echo "--restart-on-fault without checkpoints: accepted"; exit 1
fi
grep -q "restarts need checkpoints" "$work/bad.log" || { echo "--restart-on-fault without checkpoints: no message"; cat "$work/bad.log"; exit 1; }
# A service stopped cleanly (SIGTERM: exit 130) is not started again: the run ends, naming it.
cat >"$work/long.yaml" <<'YAML'
system: verification_two_mass
run: {dt_s: 0.001, duration_s: 4, pacing: real_time, restart_on_fault: 1}
verification: {mass1_kg: 1, mass2_kg: 2, stiffness_n_m: 400, x2_m: 0.05}
controls: {inputs: [{control: aux0, shape: step, start_s: 0, amplitude: 10}]}
YAML
HELIFLEX_NO_BUILD=1 timeout 60 "$src/deploy/run.sh" "$work/long.yaml" --domain "$domain" \
  --checkpoint-every-s 0.5 --restart-on-fault 1 >"$work/term.out" 2>"$work/term.log" &
runsh=$!
for _ in $(seq 1 200); do
  sleep 0.1
  f="$(sed -n 's/.*output \(.*\)$/\1/p' "$work/term.log" | head -1)"
  if [ -n "$f" ] && [ -f "$f/controls.csv" ] && [ "$(wc -l <"$f/controls.csv")" -gt 1000 ]; then
    pkill -TERM -f "heliflex-rotor --domain $domain"
    break
  fi
done
wait $runsh || true
stopped="$(tail -1 "$work/term.out")"
out="$out $stopped"
grep -q '"status": "error"' "$stopped/report.json" ||
  { echo "SIGTERM of the rotor: the run did not end"; cat "$stopped/report.json"; show_logs "$stopped"; exit 1; }
grep -q '"service": "rotor"' "$stopped/report.json" ||
  { echo "SIGTERM of the rotor: not named"; cat "$stopped/report.json"; show_logs "$stopped"; exit 1; }
if grep -q "starting it again" "$work/term.log"; then echo "a rotor stopped by SIGTERM was started again"; exit 1; fi
deploy_help="$("$src/deploy/run.sh" --help)"
for opt in --restart-on-fault --checkpoint-every-s --resume --record --format --pilot --secure --realtime --no-realtime --pin --no-pin; do
  grep -q -- "$opt" <<<"$deploy_help" || { echo "deploy/run.sh --help does not name $opt"; exit 1; }
done
echo "deploy/run.sh --restart-on-fault: ok"

# A live run flown by --pilot SCRIPT: the stick plays it, the controls fly it, the run ends ok
# and its controls replay byte-identically in heliflex-sim.
cat >"$work/live.yaml" <<'YAML'
system: bo105
aircraft: bo105.yaml
flight: {speed_kt: 0, altitude_m: 100}
fidelity: {modes_per_dof: 3, elements: 12, modal_damping: 0.02}
run: {dt_s: 0.002, duration_s: 0.5, pacing: factor, real_time_factor: 0.5}
controls: {source: live, stale_input_s: 5, trim: {theta0_deg: 7.5, theta0tr_deg: 8}}
YAML
printf 't_s,collective,longitudinal,lateral,pedals\n0,0.5,0,0,0\n3,0.6,0.2,-0.2,0.1\n' >"$work/pilot.csv"
live="$(HELIFLEX_NO_BUILD=1 timeout 120 "$src/deploy/run.sh" "$work/live.yaml" --domain "$domain" \
  --pilot "$work/pilot.csv" 2>"$work/live.log" | tail -1)"
out="$out $live"
grep -q '"status": "ok"' "$live/report.json" || { echo "live run failed:"; cat "$live/report.json"; tail -20 "$work/live.log"; show_logs "$live"; exit 1; }
grep -q "flying the pilot input of 'script:pilot.csv'" "$live/logs/controls.log" ||
  { echo "the controls did not fly the script"; cat "$live/logs/controls.log" "$live/logs/stick.log"; exit 1; }
pgrep -f "heliflex-stick.*--domain $domain" >/dev/null && { echo "heliflex-stick still running"; exit 1; }
"$src/build/bin/heliflex-sim" --replay "$live" --out "$work/replay" >/dev/null 2>&1
for f in controls.csv airframe_state.csv rotor_loads.csv rotor_state.csv blade_loads.csv; do
  cmp -s "$live/$f" "$work/replay/$f" || { echo "$f: replay differs from the live run"; exit 1; }
done
echo "deploy/run.sh --pilot SCRIPT: ok"
