#!/bin/bash
# link_firmware.sh MMPRINT FIRMWARE_ELF PLAN WORKDIR: the bridge firmware's own image in
# the emulated AVR (mmprint sim --firmware), its I2C bus carrying the emulated MD25s, against
# the host on the real serial stack — a print through it (in lockstep and over a pty), the
# host killed with SIGKILL (the firmware's watchdog must stop every motor), and the device
# reset mid-print (the host must stop cleanly, naming the last line), for the firmware and for
# the in-process bridge alike.
set -euo pipefail
mmprint=$1 elf=$2 plan=$3 work=$4
rm -rf "$work"; mkdir -p "$work"
. "$(dirname "$0")/link_sim.sh"
standing_still() {  # TRUTH.csv: the true joints and platform did not move in the last 0.2 s
  /usr/bin/python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for k in ("rot_q", "z_q", "r_q", "x_q", "y_q"):
    span = max(float(r[k]) for r in rows[-20:]) - min(float(r[k]) for r in rows[-20:])
    if span > 1e-4:
        print(f"{k} moved {span:.6f} over the last 0.2 s"); sys.exit(1)
PY
}

# 1. print --sim --firmware: the host and the emulated AVR in lockstep, as fast as they go.
"$mmprint" print -q "$plan" --sim --fast --firmware "$elf" --truth-log "$work/lockstep.truth.csv" > "$work/lockstep.out" 2>&1 ||
  fail "print --sim --firmware exited with $?"
rows=$(($(wc -l < "$work/lockstep.truth.csv") - 1))
[ "$rows" -ge 600 ] && [ "$rows" -le 700 ] || fail "print --sim --firmware: $rows truth rows"
end=$(grep -Eo 'ended +line [0-9]+, [0-9.]+ mm' "$work/lockstep.out" | grep -Eo '[0-9.]+ mm' | tr -dc 0-9.)
/usr/bin/python3 -c "import sys; sys.exit(0 if float('$end') < 2.0 else 1)" || fail "ended $end mm from the plan's end"
echo "print --sim --firmware: $rows periods, ended $end mm from the plan's end"

# 2. mmprint sim --firmware + print --port, in real time: every command applied once.
start_sim port --firmware "$elf"
"$mmprint" print -q "$plan" --port "$pty" --log "$work/log.csv" > "$work/port.out" 2>&1 || fail "print --port exited with $?"
stop_sim
grep -q "the firmware on an emulated atmega328p" "$work/port.sim.out" || fail "the simulator did not run the firmware"
rows=$(($(wc -l < "$work/log.csv") - 1))
applied=$(grep -Eo 'answered [0-9]+ commands' "$work/port.sim.out" | tr -dc 0-9)
replaced=$(grep -Eo '[0-9 ]+ replaced' "$work/port.out" | tr -dc 0-9)
[ $((applied + replaced)) -ge "$rows" ] && [ $((applied + replaced)) -le $((rows + 3)) ] ||
  fail "$rows periods but the firmware answered $applied ($replaced replaced waiting)"
sent=$(grep -Eo '[0-9 ]+ commands sent' "$work/port.out" | tr -dc 0-9)
[ "$sent" -eq "$applied" ] || fail "the host sent $sent, the firmware applied $applied"
echo "print --port on the firmware: $rows periods, $sent sent, $applied applied ($(grep -Eo 'AVR load [0-9.]+ %' "$work/port.sim.out"))"

# 3. SIGKILL of the host mid-print: the firmware's watchdog stops every motor.
start_sim kill --firmware "$elf"
"$mmprint" print -q "$plan" --port "$pty" > "$work/kill.out" 2>&1 &
host=$!
sleep 3
kill -KILL "$host"; wait "$host" 2>/dev/null || true
sleep 1
stop_sim
standing_still "$work/kill.truth.csv" || fail "the robot still moves after the host died"
echo "SIGKILL: the firmware's watchdog stopped every motor"

# 4. The device reset mid-print (SIGUSR1 to the simulator: its reset button), the firmware and
#    the in-process bridge: the host stops, says why and after which line, exit 3.
#    The robot stands where the plan starts (its start: posture), so that the reset comes in
#    the plan's own periods, not in the 10-s move to its start that print makes first.
at_start=$work/at_start.yaml
/usr/bin/python3 - "$plan" > "$at_start" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))["start"]
print(f"platform: {{initial_arm: [{s['rot_q']}, {s['z_q']}, {s['r_q']}]}}")
PY
for bridge in firmware logic; do
  args=(--config "$at_start"); [ "$bridge" = firmware ] && args+=(--firmware "$elf")
  start_sim "reset-$bridge" "${args[@]}"
  set +e
  "$mmprint" print -q "$plan" --port "$pty" --config "$at_start" > "$work/reset-$bridge.out" 2> "$work/reset-$bridge.err.out" &
  host=$!
  sleep 3.5  # the connection, then about three seconds of the plan
  kill -USR1 "$sim_pid"
  wait "$host"; status=$?
  set -e
  sleep 0.5
  stop_sim
  [ "$status" -eq 3 ] || fail "$bridge reset: print exited with $status, not 3"
  grep -Eq "the bridge restarted.*stopped after line [1-9][0-9]*" "$work/reset-$bridge.err.out" ||
    fail "$bridge reset: no clear message: $(cat "$work/reset-$bridge.err.out")"
  grep -q "the bridge reset at" "$work/reset-$bridge.sim.out" || fail "$bridge: the simulator did not reset"
  standing_still "$work/reset-$bridge.truth.csv" || fail "$bridge reset: the robot still moves"
  echo "device reset ($bridge): $(grep -Eo 'stopped after line [0-9]+' "$work/reset-$bridge.err.out"), exit 3, the robot stands"
done
rm -rf "$work"
