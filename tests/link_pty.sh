#!/bin/bash
# link_pty.sh MMPRINT PLAN WORKDIR: the whole serial stack end to end on a pseudo-
# terminal — `mmprint sim --pty-link` serving the simulated bridge (the firmware's logic on the
# simulated MD25s), `mmprint print --port` closing the loop through it, `mmprint replay`
# streaming a dry-run, and the host killed with SIGKILL mid-print: the bridge's watchdog must
# stop every motor.
set -euo pipefail
mmprint=$1 part=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
. "$(dirname "$0")/link_sim.sh"

# 0. print --sim in real time: the simulator behind a pty of its own, the host on the real
#    serial stack.
"$mmprint" print -q "$part" --sim --truth-log "$work/sim.truth.csv" > "$work/sim.out" 2>&1 || fail "print --sim exited with $?"
grep -q "on the simulated robot" "$work/sim.out" || fail "print --sim did not report"
rows=$(($(wc -l < "$work/sim.truth.csv") - 1))
[ "$rows" -ge 600 ] && [ "$rows" -le 602 ] || fail "print --sim: $rows truth rows, not 600"
echo "print --sim (real time, through a pty): $rows periods"

# 0b. Pause and resume by signal: the plan's clock ramps to a stop and back, the print takes
#     the pause longer and finishes.
"$mmprint" print -q "$part" --sim > "$work/pause.out" 2>&1 &
host=$!
sleep 2; kill -USR1 "$host"; sleep 2; kill -USR1 "$host"
wait "$host" || fail "the paused print exited with $?"
secs=$(grep -Eo 'duration +[0-9.]+ s' "$work/pause.out" | grep -Eo '[0-9.]+')
/usr/bin/python3 -c "import sys; s=float('$secs'); sys.exit(0 if 7.3 < s < 9.5 else 1)" ||
  fail "paused for ~2 s, the 6-s plan took $secs s"
echo "pause/resume (SIGUSR1): the 6-s plan took $secs s"

# 1. print --port: the closed loop over the link.
start_sim print
"$mmprint" print -q "$part" --port "$pty" --log "$work/log.csv" > "$work/print.out" 2>&1 || fail "print exited with $?"
grep -q "on the bridge at $pty" "$work/print.out" || fail "print did not say where it printed"
grep -q "ended " "$work/print.out" || fail "print did not finish"
stop_sim
grep -q " 0 watchdog stops" "$work/print.sim.out" || fail "the watchdog fired during a healthy print"
rows=$(($(wc -l < "$work/log.csv") - 1))
applied=$(grep -Eo '[0-9 ]+ commands applied' "$work/print.sim.out" | tr -dc 0-9)
replaced=$(grep -Eo '[0-9 ]+ replaced' "$work/print.out" | tr -dc 0-9)
# One command per control period, plus the stop at the start and the one at the end; one that
# waited for the window while the next came (a busy machine) was replaced by it.
[ $((applied + replaced)) -ge "$rows" ] && [ $((applied + replaced)) -le $((rows + 3)) ] ||
  fail "$rows periods but $applied commands applied and $replaced replaced"
echo "print --port: $rows periods, $applied commands applied ($replaced replaced waiting), no watchdog stop"

# 2. replay: a dry-run's bytes, every row once (or replaced, waiting, by the next), then a stop.
"$mmprint" dry-run -q "$part" -o "$work/traj.csv" > /dev/null
start_sim replay
"$mmprint" replay -q "$work/traj.csv" --port "$pty" > "$work/replay.out" 2>&1 || fail "replay exited with $?"
stop_sim
n=$(($(wc -l < "$work/traj.csv") - 1))
applied=$(grep -Eo '[0-9 ]+ commands applied' "$work/replay.sim.out" | tr -dc 0-9)
replaced=$(grep -Eo '[0-9 ]+ replaced' "$work/replay.out" | tr -dc 0-9)
[ $((applied + replaced)) -eq $((n + 1)) ] || fail "replay: $n rows + 1 stop, but $applied applied and $replaced replaced"
echo "replay: $n rows and the stop applied, each once ($replaced replaced waiting)"

# 3. SIGKILL mid-print: the bridge stops every motor by itself.
start_sim kill
"$mmprint" print -q "$part" --port "$pty" > "$work/kill.out" 2>&1 &
host=$!
sleep 3  # the connection, then about two seconds of motion
kill -KILL "$host"; wait "$host" 2>/dev/null || true
sleep 1
stop_sim
grep -q " 1 watchdog stops" "$work/kill.sim.out" || fail "no watchdog stop after the host was killed"
# The true joints stand still at the end (the stop took).
/usr/bin/python3 - "$work/kill.truth.csv" <<'PY' || fail "the robot still moves after the host died"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = rows[-20:]
for k in ("rot_q", "z_q", "r_q", "x_q", "y_q"):
    span = max(float(r[k]) for r in last) - min(float(r[k]) for r in last)
    if span > 1e-4:
        print(f"{k} moved {span:.6f} over the last 0.2 s"); sys.exit(1)
PY
echo "SIGKILL: the bridge's watchdog stopped every motor"
rm -rf "$work"
