#!/usr/bin/env bash
# check_layout.sh SOURCE_DIR: what docs/architecture.md says each folder may not do, checked on
# the sources: host/ is the command line alone (at most 2 000 lines), control/ sees no bytes or
# counts (no drivers/), the plant uses none of the host's models, only mmprint-plot links the
# drawing, and no comment cites a file outside the repository. Names each breach; exit 1 on any.
set -uo pipefail
cd "${1:?usage: check_layout.sh SOURCE_DIR}" || exit 1
bad=0
breach() { echo "layout: $*" >&2; bad=1; }
sources() { find "$@" -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort; }

host_lines=$(find host -type f \( -name '*.cpp' -o -name '*.hpp' -o -name CMakeLists.txt \) \
  -exec cat {} + | wc -l)
echo "layout: host/ holds ${host_lines} lines (at most 2000)"
[ "$host_lines" -le 2000 ] || breach "host/ has ${host_lines} lines, more than 2000: a pipeline stage belongs in runtime/ or below"

hits=$(grep -n 'mmprint/drivers/' $(sources control) /dev/null)
[ -z "$hits" ] || breach "control/ includes drivers/ (bytes and counts are the drivers' alone):"$'\n'"$hits"
grep -nE 'mmprint::drivers\b' control/CMakeLists.txt && breach "control/ links mmprint::drivers"

hits=$(grep -nE 'mmprint/(kinematics|control)/|mmprint/drivers/md25_interface' $(sources sim) /dev/null)
[ -z "$hits" ] || breach "sim/ uses the host's models (its truth is its own):"$'\n'"$hits"
grep -nE 'mmprint::(kinematics|control)\b' sim/CMakeLists.txt sim/*/CMakeLists.txt &&
  breach "sim/ links the host's models"

hits=$(grep -nE 'mmprint::plot\b([^_]|$)' $(find . -path ./build\* -prune -o -name CMakeLists.txt -print) |
  grep -vE '^\./(plot|tests|fuzz|bench)/')
[ -z "$hits" ] || breach "only mmprint-plot (and the tests) may link plot/:"$'\n'"$hits"

hits=$(grep -nE '\.\./shared|ERRATA|DESIGN\.md' $(sources core gcode planner kinematics control vision \
  runtime drivers protocol sim firmware plot host tests bench fuzz) /dev/null)
[ -z "$hits" ] || breach "a comment cites a file outside the repository:"$'\n'"$hits"

[ "$bad" -eq 0 ] && echo "layout: ok"
exit "$bad"
