#!/bin/bash
# The observers (heliflex-monitor, heliflex-view, heliflex-bridge, heliflex-relay) link the DDS plumbing and the
# message types, and nothing of the models (docs/DESIGN.md §2): no library of services/models,
# services/shell or a role's model (services/*/model) is among the shared libraries each program
# loads (ldd: the whole closure), and no source under services/{monitor,view,bridge,relay} includes a
# header found there. Usage: observers_link_no_model_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="${1:?usage: $0 BIN_DIR SOURCE_DIR}"
src="${2:?usage: $0 BIN_DIR SOURCE_DIR}"
models="libheliflex_models libheliflex_shell libheliflex_rotor_model libheliflex_airframe_model libheliflex_supervisor"
observers="heliflex-monitor heliflex-view heliflex-bridge heliflex-relay"
fail=0
for p in $observers; do
  [ -x "$bin/$p" ] || { echo "observers_link_no_model_test: $bin/$p not built" >&2; exit 1; }
  loaded="$(ldd "$bin/$p")"
  grep -q libheliflex_dds <<<"$loaded" || { echo "observers_link_no_model_test: $p does not load libheliflex_dds: is it linked statically? Then this check cannot see its libraries" >&2; exit 1; }
  for m in $models; do
    if grep -q "$m\.so" <<<"$loaded"; then
      echo "observers_link_no_model_test: $p loads $m" >&2
      fail=1
    fi
  done
done
model_dirs=("$src/services/models" "$src/services/shell" "$src"/services/*/model)
while IFS= read -r line; do
  file="${line%%:*}"
  inc="$(sed 's/.*#include "\([^"]*\)".*/\1/' <<<"$line")"
  for d in "${model_dirs[@]}"; do
    if [ -f "$d/$inc" ]; then
      echo "observers_link_no_model_test: $file includes \"$inc\", a header of ${d#"$src"/}" >&2
      fail=1
    fi
  done
done < <(grep -rn '^#include "' "$src/services/monitor" "$src/services/view" "$src/services/bridge" "$src/services/relay" \
  --include='*.cpp' --include='*.hpp')
[ "$fail" = 0 ] && echo "the observers ($observers) load and include nothing of the models"
exit "$fail"
