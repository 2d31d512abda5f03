#!/usr/bin/env bash
# Multi-host tests (issue: networked deployment): every heliflex process on its own network
# host, made with Linux network namespaces joined by veth pairs to a bridge in a switch
# namespace of their own (nothing touches the machine's own network, so tests can run in
# parallel). Addresses are those of deploy/profiles/udp-unicast.xml as shipped:
#   supervisor 10.200.0.1, rotor .2, airframe .3, controls .4, monitor .5, discovery server .6
#
#   netns_test.sh MODE BIN_DIR SOURCE_DIR WORK_DIR
#   MODE: udp | discovery-server | secure | link-down | kill-host | bench
# bench (by hand, not in ctest): prints step latency and CTR of the same scenario locally,
# locally with security, across hosts over UDP, across hosts with security and with a discovery
# server (HELIFLEX_BENCH_S simulated seconds, default 5).
#
# udp, discovery-server, secure: the run's recordings must equal the same scenario run locally
# on shared memory. link-down: the airframe host is cut off mid-run; the supervisor must end
# the run within the deadline naming the airframe and a step, every process must exit by
# itself; then the host comes back (link up, its stale airframe resumed) while a new run is
# under way on the same hosts, which must still succeed and equal the local run.
# kill-host: the rotor host's process is killed; the run ends naming the rotor.
# Exit 0 pass, 1 fail, 77 skip (not root, or no network namespaces here).
set -uo pipefail
mode="$1" bin="$2" src="$3" work="$4"
id="$$"
ns_prefix="hf${id}"
deadline_s=20  # no wait in this script is longer
fail() { echo "FAIL: $*" >&2; exit 1; }
log() { echo "[netns $mode] $*" >&2; }

[ "$(id -u)" = 0 ] || { echo "SKIP: needs root for ip netns" >&2; exit 77; }
command -v ip >/dev/null || { echo "SKIP: iproute2 missing" >&2; exit 77; }
ip netns add "${ns_prefix}probe" 2>/dev/null || { echo "SKIP: cannot create network namespaces" >&2; exit 77; }
ip netns del "${ns_prefix}probe"

rm -rf "$work" && mkdir -p "$work"
declare -A addr=([sup]=10.200.0.1 [rotor]=10.200.0.2 [air]=10.200.0.3 [ctl]=10.200.0.4 [mon]=10.200.0.5 [ds]=10.200.0.6)
hosts=(sup rotor air ctl mon)
[ "$mode" = discovery-server ] || [ "$mode" = bench ] && hosts+=(ds)
pids=()

cleanup() {
  for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null; kill -TERM "$p" 2>/dev/null; done
  for _ in $(seq 30); do
    alive=0; for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break; sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  # Whatever still runs inside a host (a wrapper's child, such as the discovery server that
  # `fastdds discovery` starts) would outlive its deleted namespace: end it first.
  for h in "${hosts[@]}"; do
    ip netns pids "${ns_prefix}$h" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
    ip netns del "${ns_prefix}$h" 2>/dev/null
  done
  ip netns del "${ns_prefix}sw" 2>/dev/null
}
trap cleanup EXIT

# --- the network: a switch namespace with a bridge, one namespace per host -------------------
ip netns add "${ns_prefix}sw"
ip -n "${ns_prefix}sw" link add br0 type bridge
ip -n "${ns_prefix}sw" link set br0 up
i=0
for h in "${hosts[@]}"; do
  ns="${ns_prefix}$h"
  ip netns add "$ns"
  ip -n "$ns" link set lo up
  ip link add "h${id}$i" type veth peer name "s${id}$i"  # names <= 15 characters
  ip link set "h${id}$i" netns "$ns"
  ip link set "s${id}$i" netns "${ns_prefix}sw"
  ip -n "$ns" link set "h${id}$i" name eth0
  ip -n "$ns" addr add "${addr[$h]}/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "${ns_prefix}sw" link set "s${id}$i" master br0
  ip -n "${ns_prefix}sw" link set "s${id}$i" up
  i=$((i + 1))
done

# --- profile and scenario -----------------------------------------------------------------------
profile="$src/deploy/profiles/udp-unicast.xml"
if [ "$mode" = discovery-server ]; then
  profile="$work/discovery-server.xml"
  sed "s|<address>127.0.0.1</address>|<address>${addr[ds]}</address>|" \
    "$src/deploy/profiles/discovery-server.xml" >"$profile"
fi
extra=()
if [ "$mode" = secure ]; then
  "$src/deploy/security/make-certs.sh" "$work/sec" >/dev/null || fail "make-certs.sh failed"
  extra=(--security "$work/sec")
fi
duration=1.0 pacing=as_fast_as_possible
case "$mode" in link-down|kill-host) duration=30.0 pacing=real_time ;; esac
cat >"$work/s.yaml" <<YAML
name: netns
system: verification_two_mass
run: {dt_s: 0.001, duration_s: $duration, pacing: $pacing, window_steps: 8}
deadlines: {discovery_s: 15, configure_s: 15, step_s: 1.5, liveliness_s: 1.0}
verification: {mass1_kg: 1.0, mass2_kg: 2.0, stiffness_n_m: 400.0, x2_m: 0.05}
controls:
  inputs:
    - {control: aux0, shape: step, start_s: 0.0, amplitude: 10.0}
YAML

# start_on HOST NAME ARGS...: a heliflex process on a host, logging to WORK/NAME.log
# With security each start is followed by 0.75 s: participants that come up at the same moment
# sometimes never finish their handshake in Fast DDS 2.9.1 (deploy/README.md "Security").
start_on() {
  local h="$1" name="$2"; shift 2
  ip netns exec "${ns_prefix}$h" "$@" >"$work/$name.log" 2>&1 &
  pids+=($!)
  last_pid=$!
  if [[ " $* " == *" --security "* ]]; then sleep 0.75; fi
}
# start_services RUN: rotor, airframe, controls, monitor, supervisor for run folder WORK/RUN
start_services() {
  local run="$1" c=(--profile "$profile" --domain 0 "${extra[@]}")
  start_on rotor "$run-rotor" "$bin/heliflex-rotor" "${c[@]}" --wait-config-s $deadline_s; rotor_pid=$last_pid
  start_on air "$run-airframe" "$bin/heliflex-airframe" "${c[@]}" --wait-config-s $deadline_s; air_pid=$last_pid
  start_on ctl "$run-controls" "$bin/heliflex-controls" "${c[@]}" --wait-config-s $deadline_s; ctl_pid=$last_pid
  start_on mon "$run-monitor" "$bin/heliflex-monitor" "${c[@]}" --out "$work/$run" --wait-s $deadline_s; mon_pid=$last_pid
  start_on sup "$run-supervisor" "$bin/heliflex-supervisor" "${c[@]}" --scenario "$work/s.yaml" \
    --out "$work/$run" --require-monitor; sup_pid=$last_pid
}
# wait_exit PID SECONDS: waits for the exit; sets `code` to its exit code (or "alive")
wait_exit() {
  local p="$1" n=$(($2 * 10))
  code=alive
  for _ in $(seq $n); do
    if ! kill -0 "$p" 2>/dev/null; then wait "$p"; code=$?; return; fi
    sleep 0.1
  done
}
rows() { [ -f "$1" ] && wc -l <"$1" || echo 0; }
wait_rows() {  # wait_rows FILE N: until FILE has N lines (at most deadline_s)
  for _ in $(seq $((deadline_s * 10))); do [ "$(rows "$1")" -ge "$2" ] && return 0; sleep 0.1; done
  return 1
}
report_field() {  # report_field REPORT KEY: a top-level or error field, without python
  tr -d '\n' <"$1" | grep -o "\"$2\": *\"[^\"]*\"\|\"$2\": *-\?[0-9]*" | head -1 | sed 's/.*: *//; s/"//g'
}
ensure_local_host() {  # a namespace with loopback only: local runs cannot meet anything else
  [ -n "${have_loc:-}" ] && return
  ip netns add "${ns_prefix}loc" && hosts+=(loc)
  ip -n "${ns_prefix}loc" link set lo up
  have_loc=1
}
# retry_secure_startup SECURE NAME ATTEMPT PID...: after a failed run NAME, true if it was a
# secure start-up that Fast DDS left without key material (deploy/README.md "Security") and another
# attempt is left; then waits for the run's processes and moves its folder aside.
retry_secure_startup() {
  local secure="$1" name="$2" attempt="$3"
  shift 3
  [ "$secure" = 1 ] && [ "$attempt" -lt 3 ] && grep -q '"step": -1' "$work/$name/report.json" 2>/dev/null || return 1
  log "secure start-up failed (Fast DDS key exchange), starting again"
  for p in "$@"; do wait_exit "$p" 30; done
  mv "$work/$name" "$work/$name-startup-failed-$attempt"
}
# run_local NAME SCENARIO [ARGS...]: every process on one host, the services on shared memory
# (--transport shm; the monitor on loopback UDP, as always); the run folder is WORK/NAME
# Shared memory is not separated by network namespaces: each mode's local runs take a domain of
# their own, so that netns tests running side by side (ctest -j2) cannot meet. Seen with domain 0
# for all: a local run's supervisor never saw its controls service for 15 s, 2026-12-16.
case "$mode" in
  udp) local_domain=182 ;; discovery-server) local_domain=183 ;; secure) local_domain=184 ;;
  link-down) local_domain=185 ;; kill-host) local_domain=186 ;; *) local_domain=187 ;;
esac
run_local() {
  local name="$1" scen="$2"; shift 2
  local c=(--domain "$local_domain" "$@") lp sp
  ensure_local_host
  for attempt in 1 2 3; do
    lp=()
    for s in rotor airframe controls; do
      start_on loc "$name-$s" "$bin/heliflex-$s" "${c[@]}" --transport shm --wait-config-s $deadline_s; lp+=($last_pid)
    done
    start_on loc "$name-monitor" "$bin/heliflex-monitor" "${c[@]}" --out "$work/$name" --wait-s $deadline_s; lp+=($last_pid)
    start_on loc "$name-supervisor" "$bin/heliflex-supervisor" "${c[@]}" --transport shm --scenario "$scen" \
      --out "$work/$name" --require-monitor; sp=$last_pid
    wait_exit "$sp" 90
    [ "$code" = 0 ] && break
    local secure=0
    [[ " $* " == *" --security "* ]] && secure=1
    retry_secure_startup $secure "$name" "$attempt" "${lp[@]}" && continue
    fail "local run $name failed: $(tail -3 "$work/$name-supervisor.log")"
  done
  for p in "${lp[@]}"; do wait_exit "$p" 30; [ "$code" = 0 ] || fail "a process of local run $name exited with $code"; done
}
# local_reference: the (1 s) scenario locally on shared memory, into WORK/local
local_reference() {
  sed "s/duration_s: [0-9.]*, pacing: [a-z_]*/duration_s: 1.0, pacing: as_fast_as_possible/" \
    "$work/s.yaml" >"$work/local.yaml"
  run_local local "$work/local.yaml"
}
# run_hosts NAME: a run on the network hosts into WORK/NAME (secure start-ups that Fast DDS left
# without key material are started again, at most 3 times in all: deploy/README.md "Security")
run_hosts() {
  local name="$1"
  for attempt in 1 2 3; do
    start_services "$name"
    wait_exit "$sup_pid" 90
    [ "$code" = 0 ] && break
    retry_secure_startup $((${#extra[@]} > 0)) "$name" "$attempt" $rotor_pid $air_pid $ctl_pid $mon_pid &&
      continue
    fail "supervisor of $name exited with $code: $(tail -3 "$work/$name-supervisor.log")"
  done
  for p in $rotor_pid $air_pid $ctl_pid $mon_pid; do
    wait_exit "$p" 30
    [ "$code" = 0 ] || fail "a service of $name did not exit cleanly ($code)"
  done
  grep -q '"status": "ok"' "$work/$name/report.json" || fail "report status of $name not ok"
}
compare_with_local() {  # compare_with_local RUN
  for f in controls.csv airframe_state.csv rotor_loads.csv rotor_state.csv; do
    [ "$(rows "$work/$1/$f")" -gt 1000 ] || fail "$1/$f has $(rows "$work/$1/$f") lines"
    cmp -s "$work/$1/$f" "$work/local/$f" || fail "$1/$f differs from the local shared-memory run"
  done
  log "$1: recordings identical to the local shared-memory run"
}

if [ "$mode" = discovery-server ]; then
  start_on ds discovery fastdds discovery -i 0 -l "${addr[ds]}" -p 11811
fi

case "$mode" in
udp | discovery-server | secure)
  local_reference
  run_hosts run
  compare_with_local run
  grep -h "latency median" "$work/run-supervisor.log" | tail -1 >&2
  ;;
bench)
  # Step latency and CTR: local vs hosts vs hosts with security (tests/README.md "Benchmarks").
  sed -i "s/duration_s: [0-9.]*, pacing: [a-z_]*/duration_s: ${HELIFLEX_BENCH_S:-5.0}, pacing: as_fast_as_possible/" "$work/s.yaml"
  "$src/deploy/security/make-certs.sh" "$work/sec" >/dev/null || fail "make-certs.sh failed"
  start_on ds discovery fastdds discovery -i 0 -l "${addr[ds]}" -p 11811
  run_local local-shm "$work/s.yaml"
  run_local local-shm-secure "$work/s.yaml" --security "$work/sec"
  profile="$src/deploy/profiles/udp-unicast.xml" extra=()
  run_hosts hosts-udp
  extra=(--security "$work/sec")
  run_hosts hosts-udp-secure
  profile="$work/discovery-server.xml" extra=()
  sed "s|<address>127.0.0.1</address>|<address>${addr[ds]}</address>|" \
    "$src/deploy/profiles/discovery-server.xml" >"$profile"
  run_hosts hosts-discovery-server
  num() { tr -d '\n ' <"$1" | grep -o "\"$2\":[0-9.e+-]*" | head -1 | cut -d: -f2; }
  printf "\n%-24s %8s %12s %10s %10s %8s\n" configuration steps "median_us" "p99_us" "max_us" CTR
  for r in local-shm local-shm-secure hosts-udp hosts-udp-secure hosts-discovery-server; do
    f="$work/$r/report.json"
    lat=$(tr -d '\n ' <"$f" | grep -o '"step_latency_us":{[^}]*}')
    printf "%-24s %8s %12.1f %10.1f %10.1f %8.4f\n" "$r" "$(num "$f" steps)" \
      "$(echo "$lat" | grep -o '"median":[0-9.e+-]*' | cut -d: -f2)" \
      "$(echo "$lat" | grep -o '"p99":[0-9.e+-]*' | cut -d: -f2)" \
      "$(echo "$lat" | grep -o '"max":[0-9.e+-]*' | cut -d: -f2)" "$(num "$f" ctr)"
  done
  ;;
link-down | kill-host)
  start_services run1
  wait_rows "$work/run1/controls.csv" 500 || fail "run did not start: $(tail -3 "$work/run1-supervisor.log")"
  t0=$(date +%s.%N)
  if [ "$mode" = link-down ]; then
    ip -n "${ns_prefix}air" link set eth0 down
    # The host is gone: its process is frozen until the host comes back (once it waits for its
    # inputs: a process frozen inside a Fast DDS write for > 0.5 s aborts on resume, deploy/README.md "Security").
    sleep 0.3
    kill -STOP "$air_pid"
    stale_air=$air_pid
    victim=airframe
  else
    kill -KILL "$rotor_pid"
    victim=rotor
  fi
  wait_exit "$sup_pid" $deadline_s
  t1=$(date +%s.%N)
  elapsed=$(echo "$t1 - $t0" | bc -l 2>/dev/null || awk "BEGIN{print $t1 - $t0}")
  [ "$code" != alive ] && [ "$code" != 0 ] || fail "supervisor exit code $code after the fault"
  # step_s 1.5 s is the run's deadline for a missing step; allow the liveliness second beside it.
  awk "BEGIN{exit !($elapsed < 3.0)}" || fail "run ended ${elapsed} s after the fault (deadline 1.5 s + 1 s)"
  service=$(report_field "$work/run1/report.json" service)
  step=$(report_field "$work/run1/report.json" step)
  [ "$service" = "$victim" ] || fail "error names '$service', expected $victim"
  [ -n "$step" ] && [ "$step" -gt 0 ] || fail "error names no step ($step)"
  log "run ended $(printf %.2f "$elapsed") s after the fault: service $service, step $step"
  for p in $rotor_pid $air_pid $ctl_pid $mon_pid; do
    [ "$mode" = link-down ] && [ "$p" = "$air_pid" ] && continue
    [ "$mode" = kill-host ] && [ "$p" = "$rotor_pid" ] && continue
    wait_exit "$p" 10
    [ "$code" != alive ] || fail "a process did not exit by itself after the fault"
  done
  [ "$(rows "$work/run1/controls.csv")" -ge 500 ] || fail "the monitor's recording is not on disk"
  if [ "$mode" = link-down ]; then
    # The host comes back while a new run is under way on the same hosts.
    ip -n "${ns_prefix}air" link set eth0 up
    local_reference
    sed -i "s/duration_s: 30.0, pacing: real_time/duration_s: 1.0, pacing: real_time/" "$work/s.yaml"
    start_services run2
    wait_rows "$work/run2/controls.csv" 200 || fail "second run did not start: $(tail -3 "$work/run2-supervisor.log")"
    kill -CONT "$stale_air"
    wait_exit "$sup_pid" 60
    [ "$code" = 0 ] || fail "second run failed ($code): $(tail -3 "$work/run2-supervisor.log")"
    for p in $rotor_pid $air_pid $ctl_pid $mon_pid; do
      wait_exit "$p" 30
      [ "$code" = 0 ] || fail "a service of the second run did not exit cleanly ($code)"
    done
    wait_exit "$stale_air" 10
    [ "$code" != 0 ] && [ "$code" != alive ] || fail "the stale airframe did not end with an error"
    log "stale airframe of the first run came back and ended with exit code $code"
    compare_with_local run2
  fi
  ;;
*) fail "unknown mode $mode" ;;
esac
log "passed"
exit 0
