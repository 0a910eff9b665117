#!/bin/bash
# link_faults.sh MMPRINT RELAY PLAN WORKDIR: the issue's faults between host and bridge, as
# processes: `mmprint sim --pty-link` as the bridge, tests/link_relay between, `mmprint print
# --port` through it. Each print must complete with every command sent applied exactly once,
# counted on both sides, and every period's command sent or replaced (waiting) by the next:
# the host's periods (its log's rows, plus its two stops) against the commands the bridge
# applied and the host replaced.
set -euo pipefail
mmprint=$1 relay=$2 part=$3 work=$4
rm -rf "$work"; mkdir -p "$work"
# Whatever ends the script, no simulator or relay is left behind (a failed case used to leave
# its relay running for good).
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.out; do echo "== $f" >&2; tail -n 5 "$f" >&2; done; exit 1; }
wait_for() { for _ in $(seq 200); do [ -e "$1" ] && return; sleep 0.02; done; fail "no $1"; }

run_case() {
  local name=$1; shift
  local dev=$work/$name.dev.pty host=$work/$name.host.pty
  "$mmprint" sim --pty-link "$dev" --seconds 120 -q --no-cameras > "$work/$name.sim.out" 2>&1 &
  local sim=$!
  wait_for "$dev"
  "$relay" --device "$dev" --link "$host" "$@" > "$work/$name.relay.out" 2>&1 &
  local relay_pid=$!
  wait_for "$host"
  "$mmprint" print -q "$part" --port "$host" --log "$work/$name.log.csv" > "$work/$name.print.out" 2>&1 ||
    fail "$name: print exited with $?"
  kill -TERM "$relay_pid"; wait "$relay_pid" || true
  kill -TERM "$sim"; wait "$sim" || fail "$name: the simulator exited with $?"
  local rows sent applied
  rows=$(($(wc -l < "$work/$name.log.csv") - 1))
  sent=$(grep -Eo '[0-9 ]+ commands sent' "$work/$name.print.out" | tr -dc 0-9)
  applied=$(grep -Eo '[0-9 ]+ commands applied' "$work/$name.sim.out" | tr -dc 0-9)
  replaced=$(grep -Eo '[0-9 ]+ replaced' "$work/$name.print.out" | tr -dc 0-9)
  [ "$applied" -eq "$sent" ] || fail "$name: the host sent $sent commands, the bridge applied $applied"
  # One a period, one stop at the end, and the stops at the start until the bridge answered.
  local written=$((sent + replaced))
  [ "$written" -ge $((rows + 2)) ] && [ "$written" -le $((rows + 22)) ] ||
    fail "$name: $rows periods but $sent commands sent and $replaced replaced"
  echo "$name: $rows periods, $sent commands sent, $applied applied, $replaced replaced waiting; $(cat "$work/$name.relay.out")"
}

run_case loss --loss 0.01 --seed 1
run_case bits --bit-error 0.001 --seed 2
run_case bursts --burst-every 700 --seed 3
run_case stalls --stall-every 1500 --stall 200 --seed 4
run_case disconnect --disconnect-at 2.5 --seed 5
rm -rf "$work"
