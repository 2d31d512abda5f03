#!/bin/bash
# Installs this build into a fresh prefix, builds tests/consumer against it with
# find_package(heliflex) and runs its tests (the rotor stepped from the installed data, the run
# fixture against the installed programs). Usage: run_consumer_test.sh BUILD_DIR CONSUMER_SRC TMP DOMAIN
set -euo pipefail
build=$1 src=$2 tmp=$3 domain=$4
rm -rf "$tmp"
mkdir -p "$tmp/run"
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
# Nothing of the source or build tree is needed: only the installed prefix.
cmake -S "$src" -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >"$tmp/configure.log"
cmake --build "$tmp/build" >"$tmp/build.log"
unset HELIFLEX_DATA_DIR HELIFLEX_BIN_DIR
HELIFLEX_PREFIX="$tmp/prefix" HELIFLEX_TEST_DIR="$tmp/run" HELIFLEX_TEST_DOMAIN="$domain" \
  "$tmp/build/consumer_tests"
