#!/bin/sh
# mmcheck_moves.sh MMPRINT MMCHECK PART.gcode OUT.csv
# Runs `mmprint check --moves` and the independent checker on its output. Exit 77 = skipped.
set -eu
mmprint=$1 checker=$2 part=$3 out=$4
if [ ! -f "$checker" ]; then echo "skipped: no checker at $checker"; exit 77; fi
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if ! "$py" -c 'import yaml' 2>/dev/null; then echo "skipped: PyYAML missing"; exit 77; fi
cfg=${out%.csv}.yaml
"$mmprint" config show > "$cfg"
"$mmprint" check -q "$part" --moves "$out" > /dev/null
"$py" "$checker" moves "$part" "$out" --config "$cfg"
