#!/bin/bash
# signals.sh MMPRINT WORKDIR PART CONFIG: every signal that ends a run, sent to each command at
# its worst moment — blocked reading a G-code file from a pipe that has gone quiet, with its
# output half-made — must end it within a second, exit 130, and leave no output and no
# temporary file. SIGPIPE must not end it: the run goes on and completes when its input does.
# Then the commands that do not read G-code: `sim` (whose way to end is a signal: exit 0, its
# link removed, its truth log whole), `replay` with the robot moving (exit 130, and the
# simulated robot's truth still from then on), and `plot` mid-drawing (exit 130, no image).
set -uo pipefail
mmprint=$1 work=$2 part=$3 config=$4
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "signals: $*" >&2; failures=$((failures + 1)); }

gcode=$'G21\nG90\nM83\nG1 Z0.3 F600\nG1 X5 Y0 E0.5 F1200\nG1 X5 Y5 E0.5\nG1 X0 Y5 E0.5\n'

# run_case NAME SIGNAL EXPECTED_RC ARGS...: the command reads the G-code from standard input,
# fed by a writer that sends a few moves and then goes quiet; the signal comes while it waits.
run_case() {
  local name=$1 sig=$2 want=$3
  shift 3
  local dir="$work/$name-$sig"
  mkdir -p "$dir"
  mkfifo "$dir/in"
  (printf '%s' "$gcode"; exec sleep 30) > "$dir/in" &  # then quiet, holding the pipe open
  local writer=$!
  (cd "$dir" && exec "$mmprint" "$@" < in > out.txt 2> err.txt) &
  local pid=$!
  sleep 1
  kill -s "$sig" "$pid" 2> /dev/null || fail "$name: it was gone before $sig"
  local waited=0
  while kill -0 "$pid" 2> /dev/null && [ "$waited" -lt 20 ]; do sleep 0.05; waited=$((waited + 1)); done
  if kill -0 "$pid" 2> /dev/null; then
    if [ "$want" = 130 ]; then
      fail "$name: still running 1 s after SIG$sig"
      kill -9 "$pid"
    fi
    kill "$writer" 2> /dev/null  # SIGPIPE: the input ends, the run completes
  fi
  wait "$pid"
  local rc=$?
  kill "$writer" 2> /dev/null
  wait "$writer" 2> /dev/null
  [ "$rc" = "$want" ] || fail "$name: SIG$sig: exit $rc, not $want ($(tr '\n' ' ' < "$dir/err.txt"))"
  if [ "$want" = 130 ]; then
    [ ! -e "$dir/out.csv" ] || fail "$name: SIG$sig left out.csv"
  fi
  local left
  left=$(find "$dir" -name '*.tmp-*' | head -3)
  [ -z "$left" ] || fail "$name: SIG$sig left a temporary file: $left"
}

for sig in INT TERM HUP QUIT USR2 ALRM; do
  run_case check "$sig" 130 check -
  run_case dry-run "$sig" 130 dry-run - -o out.csv
  run_case print "$sig" 130 print - --sim --fast --no-vision -q
done
run_case dry-run PIPE 0 dry-run - -o out.csv
[ -s "$work/dry-run-PIPE/out.csv" ] || fail "dry-run: after SIGPIPE, no complete output"

# Waits up to a second for process $1 to end; says whether it did.
ended_within_a_second() {
  local waited=0
  while kill -0 "$1" 2> /dev/null && [ "$waited" -lt 20 ]; do sleep 0.05; waited=$((waited + 1)); done
  ! kill -0 "$1" 2> /dev/null
}
wait_for_file() { for _ in $(seq 200); do [ -e "$1" ] && return 0; sleep 0.02; done; return 1; }
now() { date +%s.%N; }

# The simulator, and replay's robot: started with a truth log; "$dir/started" holds the wall
# time its link appeared (its clock's start, within the link's making).
start_sim() {
  local dir=$1
  "$mmprint" sim --pty-link "$dir/robot.pty" --config "$config" --no-cameras -q \
    --truth-log "$dir/truth.csv" > "$dir/sim.txt" 2>&1 &
  sim=$!
  wait_for_file "$dir/robot.pty" || fail "sim: no link after 4 s ($(tr '\n' ' ' < "$dir/sim.txt"))"
  now > "$dir/started"
}

# The most any joint or the platform moved between sim times $2 and $3 [m, rad] in truth $1.
moved_between() {
  awk -F, -v from="$2" -v to="$3" '
    NR == 1 || $1 < from || $1 > to { next }
    !seen { for (i = 2; i <= 7; i++) first[i] = $i; seen = 1 }
    { for (i = 2; i <= 7; i++) { d = $i - first[i]; if (d < 0) d = -d; if (d > most) most = d } }
    END { printf "%.6f\n", most + 0 }' "$1"
}

"$mmprint" dry-run "$part" --config "$config" -o "$work/traj.csv" > /dev/null 2>&1 ||
  fail "dry-run of $part failed"
for sig in INT TERM HUP QUIT USR2 ALRM; do
  # sim: stopped by the signal, as a person stops it with Ctrl-C.
  dir="$work/sim-$sig"; mkdir -p "$dir"
  start_sim "$dir"
  sleep 0.5
  kill -s "$sig" "$sim"
  ended_within_a_second "$sim" || { fail "sim: still running 1 s after SIG$sig"; kill -9 "$sim"; }
  wait "$sim"; rc=$?
  [ "$rc" = 0 ] || fail "sim: SIG$sig: exit $rc, not 0 ($(tr '\n' ' ' < "$dir/sim.txt"))"
  [ ! -e "$dir/robot.pty" ] && [ ! -L "$dir/robot.pty" ] || fail "sim: SIG$sig left its link"
  rows=$(awk -F, 'NF != 11 { bad = 1 } END { print bad ? -1 : NR - 1 }' "$dir/truth.csv" 2> /dev/null)
  [ "${rows:--1}" -gt 10 ] || fail "sim: SIG$sig: the truth log is not whole ($rows rows)"
  [ -z "$(find "$dir" -name '*.tmp-*')" ] || fail "sim: SIG$sig left a temporary file"

  # replay: the robot moving when the signal comes; it must be still from then on.
  dir="$work/replay-$sig"; mkdir -p "$dir"
  start_sim "$dir"
  "$mmprint" replay "$work/traj.csv" --port "$dir/robot.pty" --config "$config" -q \
    > "$dir/out.txt" 2> "$dir/err.txt" &
  pid=$!
  sleep 3
  sent=$(now)
  kill -s "$sig" "$pid" 2> /dev/null || fail "replay: it was gone before SIG$sig"
  ended_within_a_second "$pid" || { fail "replay: still running 1 s after SIG$sig"; kill -9 "$pid"; }
  wait "$pid"; rc=$?
  [ "$rc" = 130 ] || fail "replay: SIG$sig: exit $rc, not 130 ($(tr '\n' ' ' < "$dir/err.txt"))"
  sleep 1
  kill -INT "$sim"; wait "$sim"
  at=$(awk -v a="$sent" -v b="$(cat "$dir/started")" 'BEGIN { printf "%.3f", a - b }')
  before=$(moved_between "$dir/truth.csv" "$(awk -v t="$at" 'BEGIN { print t - 0.5 }')" "$at")
  after=$(moved_between "$dir/truth.csv" "$(awk -v t="$at" 'BEGIN { print t + 0.15 }')" 1e9)
  awk -v m="$before" 'BEGIN { exit !(m > 0.001) }' ||
    fail "replay: SIG$sig: the robot moved only $before in the 0.5 s before it: this tests nothing"
  # Still once the boards have ramped down (about 0.1 s): stopped by replay, not by the bridge's
  # watchdog, which would let them run 0.2 s more (measured 0.000000 in every run from 0.15 s on).
  awk -v m="$after" 'BEGIN { exit !(m < 0.00001) }' ||
    fail "replay: SIG$sig: the robot moved $after (m or rad) from 0.15 s after the signal on"
  echo "replay SIG$sig at ${at} s: moved $before before, $after after"
done

# plot: a dry-run's CSV six hundred times over, one after another (940 000 rows, about 2 s
# of drawing); the signal comes while it reads.
awk -F, -v OFS=, 'NR == 1 { print; next } { row[++n] = $0; t[n] = $1 }
  END { span = t[n] + 0.01
        for (k = 0; k < 600; k++) for (i = 1; i <= n; i++) {
          $0 = row[i]; $1 = sprintf("%.2f", t[i] + k * span); print } }' \
  "$work/traj.csv" > "$work/long.csv"
for sig in INT TERM HUP QUIT USR2 ALRM; do
  dir="$work/plot-$sig"; mkdir -p "$dir"
  (cd "$dir" && exec "$mmprint" plot "$work/long.csv" -o out.png > out.txt 2> err.txt) &
  pid=$!
  sleep 0.4
  kill -s "$sig" "$pid" 2> /dev/null || fail "plot: it was gone before SIG$sig"
  ended_within_a_second "$pid" || { fail "plot: still running 1 s after SIG$sig"; kill -9 "$pid"; }
  wait "$pid"; rc=$?
  [ "$rc" = 130 ] || fail "plot: SIG$sig: exit $rc, not 130 ($(tr '\n' ' ' < "$dir/err.txt"))"
  [ ! -e "$dir/out.png" ] || fail "plot: SIG$sig left out.png"
  [ -z "$(find "$dir" -name '*.tmp-*')" ] || fail "plot: SIG$sig left a temporary file"
done
rm -f "$work/long.csv"

if [ "$failures" -gt 0 ]; then
  echo "signals: $failures failures" >&2
  exit 1
fi
echo "signals: every stop stopped (6 signals × check, dry-run, print --sim, sim, replay, plot), SIGPIPE ignored"
