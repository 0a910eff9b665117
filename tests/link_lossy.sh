#!/bin/bash
# link_lossy.sh MMPRINT RELAY GCODE CONFIG WORKDIR [RUNS]: a whole small part printed over a line
# that does everything issue 6 promised to survive at once — 1 % of the bytes lost, 0.1 % of the
# bits flipped, a 50-byte burst lost every 0.7 s, a 200-ms stall every 1.5 s — as processes:
# `mmprint sim --pty-link` as the bridge, tests/link_relay between, `mmprint print --port`
# through it; RUNS times (10 unless set), each with its own seed. Every run must complete (exit
# 0, the file's end reached), and the extruder's count must be exact: the steps the simulated
# stepper made equal the host's running total, and that total equals the file's last E. A
# set-point that waits is replaced by a newer one (the line lowers the rate), so the link
# never gives up; over the runs some must have been, or this tests nothing.
set -euo pipefail
mmprint=$1 relay=$2 part=$3 config=$4 work=$5 runs=${6:-10}
rm -rf "$work"; mkdir -p "$work"
# A copy of the part: a print that stops leaves PART.resume beside it, not in the sources.
cp "$part" "$work/part.gcode"; part=$work/part.gcode
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.out; do echo "== $f" >&2; tail -n 5 "$f" >&2; done; exit 1; }
wait_for() { for _ in $(seq 200); do [ -e "$1" ] && return; sleep 0.02; done; fail "no $1"; }
count() { grep -Eo "[0-9 ]+ $1" "$2" | tail -n 1 | tr -dc 0-9; }  # "1 234 commands sent" → 1234

# The file's E at its end, in steps (absolute E; print_head.extruder_steps per metre).
per_m=$("$mmprint" config show --config "$config" | awk '$1 == "extruder_steps:" { print $2 }')
last_e=$(grep -Eo '^G1 [^;]*E-?[0-9.]+' "$part" | tail -n 1 | grep -Eo 'E-?[0-9.]+' | tr -d E)
expected=$(/usr/bin/python3 -c "print(round($last_e * $per_m / 1000))")
# README.md quotes the steps of a run.
[ -z "${QUOTED_STEPS:-}" ] || [ "$expected" -eq "$QUOTED_STEPS" ] ||
  fail "the part's extruder makes $expected steps, README.md quotes $QUOTED_STEPS"

# This judges the link, not the print: a 200-ms stall leaves the arm's leadscrew running on
# for a fifth of a second, 5 mm off at the nozzle, and the following-error alarm stops such a
# print (checked last, below). The link's runs raise it out of the way.
link_config=$work/link.yaml
{ cat "$config"; printf '\nprint: {max_following_error: 0.05}\n'; } > "$link_config"

replaced_all=0 stops_all=0
for seed in $(seq "$runs"); do
  dev=$work/$seed.dev.pty host=$work/$seed.host.pty
  "$mmprint" sim --pty-link "$dev" --seconds 120 -q --no-cameras --config "$config" > "$work/$seed.sim.out" 2>&1 &
  sim=$!
  wait_for "$dev"
  "$relay" --device "$dev" --link "$host" --loss 0.01 --bit-error 0.001 --burst-every 700 \
    --stall-every 1500 --stall 200 --seed "$seed" > "$work/$seed.relay.out" 2>&1 &
  relay_pid=$!
  wait_for "$host"
  "$mmprint" print -q "$part" --config "$link_config" --port "$host" > "$work/$seed.print.out" 2>&1 ||
    fail "seed $seed: print exited with $?: $(tail -n 1 "$work/$seed.print.out")"
  grep -q "ended " "$work/$seed.print.out" || fail "seed $seed: print did not reach the file's end"
  kill -TERM "$relay_pid"; wait "$relay_pid" || true
  kill -TERM "$sim"; wait "$sim" || fail "seed $seed: the simulator exited with $?"
  sent=$(count "commands sent" "$work/$seed.print.out")
  replaced=$(count "replaced" "$work/$seed.print.out")
  applied=$(count "commands applied" "$work/$seed.sim.out")
  host_steps=$(grep -Eo 'extruder at -?[0-9 ]+ steps' "$work/$seed.print.out" | tr -dc 0-9-)
  made=$(grep -Eo 'extruder at -?[0-9 ]+ steps' "$work/$seed.sim.out" | tr -dc 0-9-)
  stops=$(count "watchdog stops" "$work/$seed.sim.out")
  [ "$applied" -eq "$sent" ] || fail "seed $seed: the host sent $sent set-points, the bridge applied $applied"
  [ "$host_steps" -eq "$expected" ] ||
    fail "seed $seed: the host's extruder total is $host_steps steps, the file's E $last_e mm is $expected"
  [ "$made" -eq "$host_steps" ] ||
    fail "seed $seed: the simulated stepper made $made steps of the host's $host_steps"
  echo "seed $seed: $sent set-points sent and applied, $replaced replaced waiting, $stops watchdog stops; extruder $made of $expected steps; $(cat "$work/$seed.relay.out")"
  replaced_all=$((replaced_all + replaced)) stops_all=$((stops_all + stops))
done
# With the default following-error limit (2 mm) the same line's stalls stop the print as a
# print fault, naming the error (measured: 3.9 and 5.2 mm at the nozzle, the horizontal
# leadscrew running on through a stall).
dev=$work/fault.dev.pty host=$work/fault.host.pty
"$mmprint" sim --pty-link "$dev" --seconds 120 -q --no-cameras --config "$config" > "$work/fault.sim.out" 2>&1 &
sim=$!
wait_for "$dev"
"$relay" --device "$dev" --link "$host" --loss 0.01 --bit-error 0.001 --burst-every 700 \
  --stall-every 1500 --stall 200 --seed 1 > "$work/fault.relay.out" 2>&1 &
relay_pid=$!
wait_for "$host"
code=0
"$mmprint" print -q "$part" --config "$config" --port "$host" > "$work/fault.print.out" 2>&1 || code=$?
kill -TERM "$relay_pid"; wait "$relay_pid" || true
kill -TERM "$sim"; wait "$sim" || fail "fault run: the simulator exited with $?"
[ "$code" -eq 4 ] || fail "the stalling line with the default following-error limit: print exited $code, not 4"
grep -q "print fault: following error at line" "$work/fault.print.out" ||
  fail "the print fault did not name the following error"
echo "default limits on the same line: $(grep -Eo 'following error at line [0-9]+: the nozzle [0-9.]+ mm' "$work/fault.print.out"), exit 4"

[ "$runs" -eq "${QUOTED_RUNS:-$runs}" ] || fail "$runs runs, README.md quotes $QUOTED_RUNS"
[ "$replaced_all" -gt 0 ] || fail "no set-point was ever replaced: the line was not lossy enough to test anything"
echo "$runs runs completed, every extruder step made once ($expected a run); $replaced_all set-points replaced, $stops_all watchdog stops in all"
rm -rf "$work"
