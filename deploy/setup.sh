#!/usr/bin/env bash
# Installs what heliflex needs to build, run and test on Debian 12 (as root), if it is missing.
set -euo pipefail
PACKAGES=(
  cmake ninja-build g++ ccache pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox iproute2 procps
  libhdf5-dev hdf5-tools
  openssl libssl-dev
  cyclonedds-dev cyclonedds-tools
  clang libclang-rt-14-dev
  libsdl2-dev
  libcpp-httplib-dev chromium
  tshark
)
# HELIFLEX_WITH_FLIGHTGEAR=1: FlightGear too, for heliflex-bridge's visual test (about 1.8 GB and
# 1.5 min; .ci/run asks for it). xvfb and dbus: fgfs renders under xvfb-run and needs a D-Bus
# session (dbus-run-session).
if [ "${HELIFLEX_WITH_FLIGHTGEAR:-0}" = 1 ]; then
  PACKAGES+=(flightgear xvfb xauth dbus)
fi
# npm: heliflex-view's build fetches its plotting library from the npm registry. Any npm will do
# (a machine's own Node.js often brings one); Debian's package only where there is none.
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "heliflex setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "heliflex setup: missing packages and not root; install them with apt-get: ${missing[*]}" >&2
    exit 2
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
