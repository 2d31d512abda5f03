#!/usr/bin/env bash
# Configures and builds heliflex into build/ (Release, Ninja, ccache if present, -j2).
#   deploy/build.sh              everything: programs, tests, benchmarks, fuzz targets
#   deploy/build.sh TARGET...    only these targets and what they need (deploy/run.sh: the
#                                programs it starts)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/deploy/setup.sh"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=()
[ $# -gt 0 ] && targets=(--target "$@")
cmake --build "$root/build" -j "${HELIFLEX_JOBS:-2}" "${targets[@]}"
