# Sourced by the link tests (link_pty.sh, link_firmware.sh, link_truth.sh): `mmprint sim` on a
# pseudo-terminal in the background (for $sim_seconds, 60 s unless set) and its clean end (without the cameras' streams: these
# tests are about the link; link_cameras.sh has them). Needs $mmprint, $work; sets $pty.
pty=$work/robot.pty
fail() { echo "FAIL: $*" >&2; tail -n 5 "$work"/*.out >&2 || true; exit 1; }
start_sim() {  # NAME [sim's options …]: truth log NAME.truth.csv, output NAME.sim.out
  local name=$1; shift
  "$mmprint" sim --pty-link "$pty" --truth-log "$work/$name.truth.csv" --seconds "${sim_seconds:-60}" -q --no-cameras "$@" > "$work/$name.sim.out" 2>&1 &
  sim_pid=$!
  for _ in $(seq 100); do [ -e "$pty" ] && return; sleep 0.02; done
  fail "the simulator made no $pty"
}
stop_sim() {
  kill -TERM "$sim_pid"; wait "$sim_pid" || fail "the simulator exited with $?"
  [ ! -e "$pty" ] || fail "the simulator left $pty behind"
}
