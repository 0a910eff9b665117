#!/bin/bash
# signals.sh MMPRINT WORKDIR: every signal that ends a run, sent to each command at its worst
# moment — blocked reading a G-code file from a pipe that has gone quiet, with its output
# half-made — must end it within a second, exit 130, and leave no output and no temporary
# file. SIGPIPE must not end it: the run goes on and completes when its input does.
set -uo pipefail
mmprint=$1 work=$2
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

if [ "$failures" -gt 0 ]; then
  echo "signals: $failures failures" >&2
  exit 1
fi
echo "signals: every stop stopped (6 signals × check, dry-run, print --sim), SIGPIPE ignored"
