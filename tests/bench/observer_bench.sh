#!/bin/bash
# Observer cost (issue 14): the two-mass verification run (as fast as possible, D s, default
# 10) with no observer and with each kind of observer beside it; CTR from report.json,
# conditions interleaved run by run, and each observer's own CPU while the run is up (from
# /proc, every 0.2 s). Times things: not a ctest test (ctest runs it briefly: bench.observer_bench_runs).
#   none       only the services and the supervisor
#   reliable   heliflex-monitor (RELIABLE readers, records everything)
#   reliable-hdf5  heliflex-monitor --format hdf5 (the same, recording HDF5 instead of CSV)
#   besteffort heliflex-monitor --best-effort
#   stopped    heliflex-monitor, SIGSTOPped once it has recorded 200 steps
#   killed     heliflex-monitor, SIGKILLed once it has recorded 200 steps
#   cyclone    heliflex-cyclone-reader (Cyclone DDS, reliable, KEEP_LAST 1, takes)
#   fastdds-never  heliflex-qos-reader (Fast DDS over UDP, reliable, KEEP_ALL, never takes)
#   be1, be2, be4  1, 2 or 4 outside readers of the per-step topics: heliflex-qos-reader each
#              (Fast DDS over UDP, best effort, KEEP_LAST 1, takes); the CPU column is the first's; not in the default
#              list: HELIFLEX_OBSERVER_CONDITIONS="none be1 be2 be4" (issue 35, readers at constant cost)
#   mbe1, mbe2, mbe4  the same readers, each also announcing one UDP multicast locator
#              (--multicast 239.255.0.1:PORT): a writer sends each sample once to the group for
#              all of them (Fast DDS selects a multicast locator two readers share); not in the
#              default list
#   relay1, relay4 heliflex-relay to domain D+40 with 1 or 4 such readers there (not in the
#              default list); the CPU column is the relay's
#   cyclone-never  heliflex-cyclone-reader (reliable, KEEP_ALL, never takes)
#   view       heliflex-view (best effort, 30 frames a second) with a client on its /events
#   bridge     heliflex-bridge sending FlightGear packets (60 a second) and DIS PDUs to loopback
#              ports nobody listens on (what sending costs; the run's cost is its DDS reading)
#   busy       no observer: one busy loop (`yes > /dev/null`, normal priority) beside the run,
#              what any process that takes a core's worth of CPU costs it on this machine
#
#   tests/bench/observer_bench.sh [--runs N] [--duration D] [--bin DIR] [--domain D]
#                                 [--scenario FILE]
# --scenario runs FILE (e.g. deploy/scenarios/default.yaml, the main job) instead of the
# two-mass run; --duration is then unused. The CTR is report.json's (the flight's steps).
# HELIFLEX_OBSERVER_CONDITIONS="none stopped ..." runs only those conditions.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$root/build/bin"
domain=153
runs=3
duration=10
scenario=""
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$(cd "$2" && pwd)"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --scenario) scenario="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"; shift 2 ;;
    *) echo "observer_bench.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
conditions="${HELIFLEX_OBSERVER_CONDITIONS:-none reliable reliable-hdf5 besteffort stopped killed fastdds-never cyclone cyclone-never view bridge busy}"
if [ ! -x "$bin/heliflex-cyclone-reader" ]; then  # built only with Cyclone DDS installed
  conditions="$(for c in $conditions; do case "$c" in cyclone*) ;; *) printf '%s ' "$c" ;; esac; done)"
fi
work="$(mktemp -d /tmp/heliflex-observer-bench.XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null || true; kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
cat > "$work/s.yaml" <<YAML
name: observer-bench
system: verification_two_mass
run: {dt_s: 0.001, duration_s: $duration, pacing: as_fast_as_possible, window_steps: 16}
deadlines: {discovery_s: 10, configure_s: 10, step_s: 1.5, liveliness_s: 1.0}
verification: {mass1_kg: 1.0, mass2_kg: 2.0, stiffness_n_m: 400.0, x2_m: 0.05}
controls:
  inputs:
    - {control: aux0, shape: step, start_s: 0.0, amplitude: 10.0}
YAML
cat > "$work/cyclone.xml" <<XML
<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces></General><Discovery><Peers><Peer address="127.0.0.1"/></Peers><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><SPDPInterval>1s</SPDPInterval></Discovery></Domain></CycloneDDS>
XML
sc="$work/s.yaml"
if [ -n "$scenario" ]; then
  sc="$work/$(basename "$scenario")"  # report.json names the scenario by this file name
  cp "$scenario" "$sc"
  duration=300  # only the observers' own time limits (they are stopped at the run's end)
fi

ticks() { awk '{print $14 + $15}' "/proc/$1/stat" 2>/dev/null; }  # user + system CPU of PID

one_run() {  # one_run CONDITION OUT -> prints the CTR
  local c="$1" out="$2" d="$domain" obs="" extra=()
  mkdir -p "$out"
  pids=()
  for svc in rotor airframe controls; do
    "$bin/heliflex-$svc" --domain "$d" >"$out/$svc.log" 2>&1 & pids+=($!)
  done
  case "$c" in
    reliable|stopped|killed) "$bin/heliflex-monitor" --domain "$d" --out "$out/rec" >"$out/monitor.log" 2>&1 & obs=$! ;;
    reliable-hdf5) "$bin/heliflex-monitor" --domain "$d" --format hdf5 --out "$out/rec" >"$out/monitor.log" 2>&1 & obs=$! ;;
    besteffort) "$bin/heliflex-monitor" --domain "$d" --best-effort --out "$out/rec" >"$out/monitor.log" 2>&1 & obs=$! ;;
    cyclone) CYCLONEDDS_URI="file://$work/cyclone.xml" "$bin/heliflex-cyclone-reader" "$d" reliable volatile 1 take $((duration + 10)) >"$out/cyclone.log" 2>&1 & obs=$! ;;
    cyclone-never) CYCLONEDDS_URI="file://$work/cyclone.xml" "$bin/heliflex-cyclone-reader" "$d" reliable volatile 0 never $((duration + 10)) >"$out/cyclone.log" 2>&1 & obs=$! ;;
    view) "$bin/heliflex-view" --domain "$d" --http "127.0.0.1:$((18000 + d))" >"$out/view.log" 2>&1 & obs=$!
          (sleep 0.5; curl -s -N --max-time $((duration + 20)) "http://127.0.0.1:$((18000 + d))/events" >/dev/null) & pids+=($!) ;;
    bridge) "$bin/heliflex-bridge" --domain "$d" --fg "127.0.0.1:$((19000 + d))@60" --dis "127.0.0.1:$((19300 + d))" >"$out/bridge.log" 2>&1 & obs=$! ;;
    busy) yes >/dev/null & obs=$! ;;
    fastdds-never) "$bin/heliflex-qos-reader" --domain "$d" --reliability reliable --history 0 --take false --listen-s $((duration + 10)) >"$out/qos.log" 2>&1 & obs=$! ;;
    be1|be2|be4)
      for i in $(seq 1 "${c#be}"); do
        "$bin/heliflex-qos-reader" --domain "$d" --reliability best_effort --history 1 --take true --listen-s $((duration + 10)) >"$out/qos-$i.log" 2>&1 &
        if [ "$i" = 1 ]; then obs=$!; else extra+=($!); fi
      done ;;
    mbe1|mbe2|mbe4)
      for i in $(seq 1 "${c#mbe}"); do
        "$bin/heliflex-qos-reader" --domain "$d" --reliability best_effort --history 1 --take true --listen-s $((duration + 10)) \
          --multicast "239.255.0.1:$((17900 + d))" >"$out/qos-$i.log" 2>&1 &
        if [ "$i" = 1 ]; then obs=$!; else extra+=($!); fi
      done ;;
    relay1|relay4)
      "$bin/heliflex-relay" --domain "$d" --to-domain $((d + 40)) >"$out/relay.log" 2>&1 & obs=$!
      for i in $(seq 1 "${c#relay}"); do
        "$bin/heliflex-qos-reader" --domain $((d + 40)) --reliability best_effort --history 1 --take true --listen-s $((duration + 10)) >"$out/qos-$i.log" 2>&1 & extra+=($!)
      done ;;
  esac
  if [ -n "$obs" ]; then pids+=("$obs"); fi
  sleep 1
  if [ -n "$obs" ] && ! kill -0 "$obs" 2>/dev/null; then
    echo "observer_bench.sh: $c: the observer exited at its start (logs in $out)" >&2
    tail -n 3 "$out"/*.log >&2 || true
    exit 1
  fi
  local req=()
  case "$c" in reliable|reliable-hdf5|besteffort|stopped|killed) req=(--require-monitor) ;; esac
  "$bin/heliflex-supervisor" --domain "$d" --scenario "$sc" --out "$out" "${req[@]}" >"$out/supervisor.log" 2>&1 &
  local sup=$! sampler=""
  # The observer's own CPU time during the run (user + system clock ticks, from the run's start
  # to its end or the observer's death), sampled every 0.2 s with shell builtins only: the
  # sampler of awk and date every 50 ms that this was before took CPU from the run in the
  # observed conditions alone (about 15 % of the main job's CTR on the 2-core machine,
  # 2026-12-22).
  if [ -n "$obs" ]; then
    (t0=""; s0="$EPOCHREALTIME"
     while kill -0 "$sup" 2>/dev/null; do
       if { read -r -a st < "/proc/$obs/stat"; } 2>/dev/null; then
         t=$((st[13] + st[14])); [ -z "$t0" ] && t0=$t
         echo "$((t - t0)) $(( (${EPOCHREALTIME/./} - ${s0/./}) / 1000 ))e-3" >"$out/observer_ticks"
       fi
       sleep 0.2
     done) &
    sampler=$!
  fi
  if [ "$c" = stopped ] || [ "$c" = killed ]; then
    # Once the run is under way (the monitor has recorded 200 steps; at most 20 s).
    for _ in $(seq 1 400); do
      [ "$(wc -l 2>/dev/null < "$out/rec/controls.csv" || echo 0)" -gt 200 ] && break
      sleep 0.05
    done
    if [ "$c" = stopped ]; then kill -STOP "$obs"; else kill -KILL "$obs"; fi
  fi
  wait "$sup" || true
  [ -n "$sampler" ] && { wait "$sampler" 2>/dev/null || true; }
  for p in "${extra[@]}"; do kill -TERM "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    if [ "$p" = "$obs" ] || [ "$c" = view ] || [ "$c" = bridge ]; then kill -CONT "$p" 2>/dev/null || true; kill -TERM "$p" 2>/dev/null || true; fi
    wait "$p" 2>/dev/null || true
  done
  pids=()
  # A failed run has no CTR to compare: say so instead of a number.
  python3 -c "
import json, sys
j = json.load(open(sys.argv[1]))
if j['status'] != 'ok':
    print('observer_bench.sh: %s: the run failed: %s' % (sys.argv[2], j.get('error')), file=sys.stderr)
print(j['timing']['ctr'] if j['status'] == 'ok' else 'nan')" "$out/report.json" "$c"
}

declare -A ctr
for r in $(seq 1 "$runs"); do
  for c in $conditions; do
    ctr[$c]="${ctr[$c]:-} $(one_run "$c" "$work/$c-$r")"
    domain=$((domain + 1))  # a fresh domain per run: nothing of the last one is left on it
  done
done
base=$(echo ${ctr[none]} | tr ' ' '\n' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
if [ -n "$scenario" ]; then what="$(basename "$scenario")"; else what="two-mass $duration s as fast as possible"; fi
first="${conditions%% *}"
flown="$(python3 -c "import json, sys; print(json.load(open(sys.argv[1])).get('scenario'))" "$work/$first-1/report.json")"
printf "observer cost, %s (scenario '%s'), %d interleaved runs (%s, %s)\n" "$what" "$flown" "$runs" "$(date -u +%F)" "$(hostname)"
printf "%-14s %-28s %-8s %-9s %s\n" condition "CTR per run" median "vs none" "observer's CPU while the run was up (cores, per run)"
tck="$(getconf CLK_TCK)"
for c in $conditions; do
  med=$(echo ${ctr[$c]} | tr ' ' '\n' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  cores=""
  for r in $(seq 1 "$runs"); do
    f="$work/$c-$r/observer_ticks"
    if [ -f "$f" ]; then
      cores="$cores $(awk -v tck="$tck" '{ if ($2 > 0) printf "%.2f", $1 / tck / $2; else printf "-" }' "$f")"
    else
      cores="$cores -"
    fi
  done
  printf "%-14s %-28s %-8.4f %-9s %s\n" "$c" "$(for v in ${ctr[$c]}; do printf '%.4f ' "$v"; done)" "$med" "$(python3 -c "print('%+.1f %%' % (100*(float('$med')/float('$base')-1)))")" "$cores"
done
