#!/usr/bin/env bash
# Pilot input latency in a real-time live run: deploy/run.sh flies a live scenario (the main
# job's fidelity by default) and pilot_latency_bench is its pilot, timing PilotInput ->
# ControlInputs -> AirframeState (deploy/README.md "Live controls").
#   tests/bench/pilot_latency.sh [--fidelity main|fast] [--changes N] [--domain D] [--transport shm|udp]
# --transport: how the bench's own readers and its writer attach (default udp, as monitors do).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
fidelity=main
changes=40
domain=194
transport=udp
while [ $# -gt 0 ]; do
  case "$1" in
    --fidelity) fidelity="$2"; shift 2 ;;
    --changes) changes="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --transport) transport="$2"; shift 2 ;;
    *) echo "pilot_latency.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
case "$fidelity" in
  main) fid="{modes_per_dof: 6, elements: 20, inflow_states: 62, unsteady_aero: true, modal_damping: 0.05}" ;;
  fast) fid="{modes_per_dof: 3, elements: 20, inflow_states: uniform, modal_damping: 0.05}" ;;
  *) echo "pilot_latency.sh: --fidelity main or fast" >&2; exit 2 ;;
esac
work="$(mktemp -d /tmp/heliflex-latency.XXXXXX)"
trap 'rm -rf "$work"' EXIT
duration=$(awk -v n="$changes" 'BEGIN { print int(n * 0.25 + 8) }')
cat >"$work/live.yaml" <<YAML
system: bo105
aircraft: bo105.yaml
flight: {speed_kt: 80, altitude_m: 500}
fidelity: $fid
trim: {type: free_flight}
run: {dt_s: 0.002, duration_s: $duration, pacing: real_time}
controls: {source: live, stale_input_s: 1}
YAML
HELIFLEX_NO_BUILD=1 "$root/deploy/run.sh" "$work/live.yaml" --domain "$domain" >"$work/run.out" 2>"$work/run.log" &
run=$!
"$root/build/bin/pilot_latency_bench" --domain "$domain" --transport "$transport" --changes "$changes"
wait $run || true
out="$(tail -1 "$work/run.out")"
echo "run folder: $out"
python3 -c "import json,sys; t=json.load(open(sys.argv[1]))['timing']; print('run: %d steps, %d late, lateness p50 %.2f p99 %.2f max %.2f ms' % (t['steps'], t['late_steps'], t['lateness_ms']['p50'], t['lateness_ms']['p99'], t['lateness_ms']['max']))" "$out/report.json"
