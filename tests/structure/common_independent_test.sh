#!/bin/bash
# common/ never depends on services/ (engineering convention; docs/DESIGN.md §2): every header
# that a file under common/ includes with quotes is found under common/ or is generated at build
# time (the IDL's heliflex.h and heliflexPubSubTypes.h, the build id), and common/CMakeLists.txt
# links no library that services/ defines. Usage: common_independent_test.sh SOURCE_DIR
set -euo pipefail
src="${1:?usage: $0 SOURCE_DIR}"
fail=0
generated="heliflex.h heliflexPubSubTypes.h heliflex_build_id.hpp"
while IFS= read -r line; do
  file="${line%%:*}"
  inc="$(sed 's/.*#include "\([^"]*\)".*/\1/' <<<"$line")"
  case " $generated " in *" $inc "*) continue ;; esac
  dir="$(dirname "$file")"
  if [ -f "$dir/$inc" ] || [ -f "$src/common/$inc" ] || [ -f "$src/common/dds/$inc" ]; then continue; fi
  echo "common_independent_test: $file includes \"$inc\", which is not under common/" >&2
  fail=1
done < <(grep -rn '^#include "' "$src/common" --include='*.cpp' --include='*.hpp')
libs="$(grep -ho 'add_library( *[A-Za-z0-9_]*' "$src"/services/CMakeLists.txt "$src"/services/*/CMakeLists.txt \
  | sed 's/add_library( *//' | sort -u)"
[ -n "$libs" ] || { echo "common_independent_test: no libraries found in services/" >&2; exit 1; }
for l in $libs; do
  if grep -n "target_link_libraries" "$src/common/CMakeLists.txt" | grep -qw "$l"; then
    echo "common_independent_test: common/CMakeLists.txt links $l, a library of services/" >&2
    fail=1
  fi
done
[ "$fail" = 0 ] && echo "common/ includes and links nothing of services/ ($(wc -w <<<"$libs") libraries checked)"
exit "$fail"
