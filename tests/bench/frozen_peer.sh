#!/bin/bash
# A service frozen at the worst moment: the airframe stops itself (SIGSTOP) right after it took
# a process-shared mutex (build/lib/libheliflex_freeze_shim.so, LD_PRELOADed), and the bench
# times how long the other processes of the run (supervisor, rotor, controls, monitor) take to
# be gone, and whether the monitor still wrote run_summary.csv. Two-mass system, real time,
# deadlines.liveliness_s 1 s. Prints a table per transport. Times things: not a ctest test.
#
#   tests/bench/frozen_peer.sh [--runs N] [--transports "udp shm"] [--bin DIR] [--domain D]
#
# On loopback UDP no process-shared mutex is taken, so the shim never fires and the airframe is
# frozen by a plain SIGSTOP 0.3 s after arming instead ("0 of N" in the third column).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$root/build/bin"
runs=5
transports="udp shm"
domain=141
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --transports) transports="$2"; shift 2 ;;
    --bin) bin="$(cd "$2" && pwd)"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    *) echo "frozen_peer.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
shim="$bin/../lib/libheliflex_freeze_shim.so"
[ -f "$shim" ] || { echo "frozen_peer.sh: $shim missing (build with -DHELIFLEX_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
work="$(mktemp -d /tmp/heliflex-frozen-peer.XXXXXX)"
touch "$work/start"  # what /dev/shm files are newer than this, the bench made
cleanup() {
  # What the killed airframe left in /dev/shm (fastdds shm clean does not know these files):
  # Fast DDS files made since the bench started that no live process maps.
  local f
  for f in /dev/shm/fastrtps_* /dev/shm/sem.fastrtps_*; do
    [ -e "$f" ] && [ "$f" -nt "$work/start" ] || continue
    grep -qs "$(basename "$f" | sed 's/^sem\.//')" /proc/[0-9]*/maps || rm -f "$f"
  done
  rm -rf "$work"
}
trap cleanup EXIT
cat >"$work/s.yaml" <<'YAML'
name: frozen-peer
system: verification_two_mass
run: {dt_s: 0.001, duration_s: 30, pacing: real_time, window_steps: 8}
deadlines: {discovery_s: 10, configure_s: 10, step_s: 1.5, liveliness_s: 1.0}
verification: {mass1_kg: 1.0, mass2_kg: 2.0, stiffness_n_m: 400.0, x2_m: 0.05}
controls:
  inputs:
    - {control: aux0, shape: step, start_s: 0.0, amplitude: 10.0}
YAML
now() { date +%s.%N; }
one_run() {  # TRANSPORT RUN -> "how seconds summary"; runs in a $(...) subshell
  local t="$1" d="$work/$1-$2" others=() a
  pids=()  # not local: the EXIT trap below reads it after the function returned
  mkdir -p "$d"
  # The subshell's own EXIT trap ends what it started (the script's trap does not see them).
  trap 'for p in "${pids[@]}"; do kill -CONT "$p"; kill -9 "$p"; done 2>/dev/null' EXIT
  for s in rotor airframe controls; do
    if [ "$s" = airframe ]; then
      LD_PRELOAD="$shim" "$bin/heliflex-$s" --domain "$domain" --transport "$t" --wait-config-s 20 >"$d/$s.log" 2>&1 &
      a=$!
    else
      "$bin/heliflex-$s" --domain "$domain" --transport "$t" --wait-config-s 20 >"$d/$s.log" 2>&1 &
      others+=($!)
    fi
    pids+=($!)
  done
  "$bin/heliflex-monitor" --domain "$domain" --out "$d/out" --wait-s 20 >"$d/monitor.log" 2>&1 &
  others+=($!); pids+=($!)
  "$bin/heliflex-supervisor" --domain "$domain" --transport "$t" --scenario "$work/s.yaml" \
    --out "$d/out" --require-monitor >"$d/supervisor.log" 2>&1 &
  others+=($!); pids+=($!)
  # 2 s into the run (steps flowing), arm the shim; fall back to a plain SIGSTOP after 0.3 s.
  local t0; t0=$(now)
  while [ "$(cat "$d/out/controls.csv" 2>/dev/null | wc -l)" -lt 1500 ]; do
    sleep 0.05
    (( $(echo "$(now) - $t0 > 20" | bc) )) && { echo "no-start 0 -"; return; }
  done
  kill -USR2 "$a"
  local how="shm-lock"
  for _ in $(seq 30); do grep -q "T (stopped)" "/proc/$a/status" && break; sleep 0.01; done
  if ! grep -q "T (stopped)" "/proc/$a/status"; then kill -STOP "$a"; how="plain"; fi
  local f; f=$(now)
  for p in "${others[@]}"; do
    while kill -0 "$p" 2>/dev/null; do
      sleep 0.01
      (( $(echo "$(now) - $f > 30" | bc) )) && break
    done
  done
  local gone; gone=$(echo "$(now) - $f" | bc)
  kill -CONT "$a" 2>/dev/null || true; kill -9 "$a" 2>/dev/null || true; wait 2>/dev/null || true
  echo "$how $gone $([ -f "$d/out/run_summary.csv" ] && echo yes || echo no)"
}
echo "frozen peer: two-mass, real time, liveliness 1 s; $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) CPUs"
echo "| transport | runs | frozen holding a shared lock | others gone after the freeze (s): min / median / max | run_summary.csv written |"
echo "|---|---|---|---|---|"
for t in $transports; do
  res=()
  # (stderr: bash's notes on the processes it reaps; the programs' logs are in their files)
  for i in $(seq "$runs"); do res+=("$(one_run "$t" "$i" 2>/dev/null)"); done
  printf '%s\n' "${res[@]}" >"$work/$t.txt"
  locked=$(grep -c "^shm-lock" "$work/$t.txt" || true)
  stats=$(awk '{print $2}' "$work/$t.txt" | sort -g | awk '{a[NR]=$1} END {printf "%.2f / %.2f / %.2f", a[1], a[int((NR+1)/2)], a[NR]}')
  summ=$(grep -c " yes$" "$work/$t.txt" || true)
  echo "| $t | $runs | $locked of $runs | $stats | $summ of $runs |"
done
