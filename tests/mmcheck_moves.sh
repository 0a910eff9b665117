#!/bin/sh
# mmcheck_moves.sh MMPRINT MMCHECK PART.gcode OUT.csv
# Runs `mmprint check --moves` and the independent checker on its output. Exit 77 = skipped.
set -eu
mmprint=$1 checker=$2 part=$3 out=$4
. "$(dirname "$0")/mmcheck_env.sh"
cfg=${out%.csv}.yaml
"$mmprint" config show > "$cfg"
"$mmprint" check -q "$part" --moves "$out" > /dev/null
"$py" "$checker" moves "$part" "$out" --config "$cfg"
