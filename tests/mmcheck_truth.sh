#!/bin/sh
# mmcheck_truth.sh MMPRINT MMCHECK PART.gcode CONFIG.yaml TRUTH.csv [PRINT OPTION...]
# Prints the part on the simulated robot (--fast, with the options given, e.g. --no-vision)
# and checks the true nozzle against the G-code's extrusion path with the independent checker (MMCHECK)
# truth (RMS limit 0.5 mm, coverage), and its RMS against $QUOTED_MM (README.md's figure), when
# set. Exit 77 = skipped.
set -eu
mmprint=$1 checker=$2 part=$3 config=$4 out=$5
shift 5
. "$(dirname "$0")/mmcheck_env.sh"
cfg=${out%.csv}.yaml
"$mmprint" config show --config "$config" > "$cfg"
"$mmprint" print -q --sim --fast "$part" --config "$config" --truth-log "$out" "$@"
status=0
"$py" "$checker" truth "$part" "$out" --config "$cfg" > "$out.check" || status=1
cat "$out.check"
quoted "the print" "$out.check" "${QUOTED_MM:-}" || status=1
rm -f "$out" "$out.check"
exit $status
