#!/bin/bash
# link_truth.sh MMPRINT MMCHECK FIRMWARE_ELF PART.gcode CONFIG.yaml WORKDIR: a part printed
# over the link, judged by the independent checker's `mmcheck.py truth` from the simulator's own truth — the
# true nozzle and the print head's true steps (e) against the G-code:
#   1. `mmprint sim --pty-link --truth-log` and `mmprint print --port` (two processes, real time);
#   2. `mmprint print --sim --fast --firmware ELF` (the firmware's image steps the extruder);
#   3. `mmprint replay` of the part's dry-run: its e column drives the extruder (the last
#      position only: open loop, the nozzle is not judged).
# With $QUOTED_PORT_MM and $QUOTED_FIRMWARE_MM, the first two runs' RMS within 25 % of what
# README.md quotes. Exit 77 = skipped (no checker or PyYAML).
set -euo pipefail
mmprint=$1 checker=$2 elf=$3 part=$4 config=$5 work=$6
. "$(dirname "$0")/mmcheck_env.sh"
rm -rf "$work"; mkdir -p "$work"
. "$(dirname "$0")/link_sim.sh"
"$mmprint" config show --config "$config" > "$work/config.yaml"

start_sim port --config "$config"
"$mmprint" print -q "$part" --port "$pty" --config "$config" > "$work/port.out" 2>&1 || fail "print --port exited with $?"
stop_sim
"$py" "$checker" truth "$part" "$work/port.truth.csv" --config "$work/config.yaml" > "$work/port.check.out" ||
  fail "print --port, judged from sim --truth-log: $(grep -E 'FAIL|RESULT' "$work/port.check.out")"
echo "sim --truth-log of print --port: $(grep -E '^FIGURE' "$work/port.check.out")"
quoted "print --port" "$work/port.check.out" "${QUOTED_PORT_MM:-}" || fail "print --port's figure moved"

"$mmprint" print -q "$part" --sim --fast --firmware "$elf" --config "$config" --truth-log "$work/fw.truth.csv" > "$work/fw.out" 2>&1 ||
  fail "print --sim --firmware exited with $?"
"$py" "$checker" truth "$part" "$work/fw.truth.csv" --config "$work/config.yaml" > "$work/fw.check.out" ||
  fail "print --sim --firmware: $(grep -E 'FAIL|RESULT' "$work/fw.check.out")"
echo "print --sim --firmware: $(grep -E '^FIGURE' "$work/fw.check.out")"
quoted "print --sim --firmware" "$work/fw.check.out" "${QUOTED_FIRMWARE_MM:-}" || fail "print --sim --firmware's figure moved"
# 3. replay: a dry-run's bytes and its e, open loop — the extruder follows the CSV's e.
"$mmprint" dry-run -q "$part" --config "$config" -o "$work/traj.csv" > /dev/null
start_sim replay --config "$config"
"$mmprint" replay -q "$work/traj.csv" --port "$pty" --config "$config" > "$work/replay.out" 2>&1 || fail "replay exited with $?"
stop_sim

# The filament: the stepper's last position is the file's, to within a step.
"$mmprint" check -q "$part" --config "$config" --moves "$work/moves.csv" > /dev/null
for run in port fw replay; do
  "$py" - "$work/moves.csv" "$work/$run.truth.csv" "$work/config.yaml" "$run" <<'PY' || fail "$run: the extruder's steps do not add up to the file's E"
import csv, sys, yaml
want = float(list(csv.DictReader(open(sys.argv[1])))[-1]['e'])
got = float(list(csv.DictReader(open(sys.argv[2])))[-1]['e'])
step = 1e3 / yaml.safe_load(open(sys.argv[3]))['print_head']['extruder_steps']  # [mm]
print(f"{sys.argv[4]}: e {got:.4f} mm at the end, the file {want:.4f} mm (a step {step:.4f} mm)")
sys.exit(0 if abs(got - want) <= 1.01 * step else 1)
PY
done
rm -rf "$work"
