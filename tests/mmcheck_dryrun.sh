#!/bin/sh
# mmcheck_dryrun.sh MMPRINT MMCHECK LINES_CHECKER PART.gcode OUT.csv [follower|lines-only]
# Runs `mmprint dry-run` and checks its CSV: with the independent checker (MMCHECK) dryrun (unless
# lines-only: its nearest-point follower cannot decide paths that turn back on themselves,
# such as PrusaSlicer's wipes or a nozzle lowered where it was lifted), and with
# check_dryrun_lines.py, which matches every row against its own G-code line. Exit 77 = skipped.
set -eu
mmprint=$1 checker=$2 lines=$3 part=$4 out=$5 mode=${6:-follower}
. "$(dirname "$0")/mmcheck_env.sh"
cfg=${out%.csv}.yaml
"$mmprint" config show > "$cfg"
"$mmprint" dry-run -q "$part" -o "$out"
status=0
if [ "$mode" != lines-only ]; then
  "$py" "$checker" dryrun "$part" "$out" --config "$cfg" || status=1
fi
MMPRINT_SHARED=$(dirname "$checker")/.. "$py" "$lines" "$part" "$out" --config "$cfg" || status=1
rm -f "$out"
exit $status
