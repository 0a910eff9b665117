#!/bin/bash
# link_cameras.sh MMPRINT MMCHECK PART.gcode CONFIG.yaml WORKDIR: the simulated cameras as a
# real robot's are seen — `mmprint sim` serves both as MJPEG over HTTP on 127.0.0.1, and
# `mmprint print --port` reads them through cv::VideoCapture (the capture code of USB cameras),
# fuses their poses with the wheels' odometry and prints the part; judged by the independent checker's
# `mmcheck.py truth` from the simulator's truth. Exit 77 = skipped (no checker or PyYAML).
set -euo pipefail
mmprint=$1 checker=$2 part=$3 config=$4 work=$5
. "$(dirname "$0")/mmcheck_env.sh"
rm -rf "$work"; mkdir -p "$work"
# Whatever ends the script, no simulator or relay is left behind (a failed case used to leave
# its relay running for good).
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT
pty=$work/robot.pty
fail() { echo "FAIL: $*" >&2; tail -n 8 "$work"/*.out >&2 || true; exit 1; }

# A free port (the default 8090 may be another sim's), in the sim's and the print's config.
port=$("$py" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
{ cat "$config"; cat <<YAML
sim:
  camera:
    stream_port: $port
vision:
  cameras:
    left: {source: "http://127.0.0.1:$port/left.mjpg"}
    right: {source: "http://127.0.0.1:$port/right.mjpg"}
YAML
} > "$work/cameras.yaml"
"$mmprint" config show --config "$work/cameras.yaml" > "$work/config.yaml"

"$mmprint" sim --pty-link "$pty" --config "$work/cameras.yaml" --truth-log "$work/truth.csv" --seconds 90 -q > "$work/sim.out" 2>&1 &
sim_pid=$!
for _ in $(seq 250); do [ -e "$pty" ] && break; sleep 0.02; done
[ -e "$pty" ] || fail "the simulator made no $pty"
grep -q "http://127.0.0.1:$port/left.mjpg" "$work/sim.out" || fail "the sim does not say where its cameras are"

# The page a browser opens, through bash's own TCP (no curl on a bare machine).
exec 3<>"/dev/tcp/127.0.0.1/$port"
printf 'GET / HTTP/1.0\r\n\r\n' >&3
page=$(timeout 5 cat <&3) || true
exec 3<&-
grep -q '<img src="/right.mjpg"' <<<"$page" || fail "no page at http://127.0.0.1:$port/: ${page:0:200}"

# A second sim on the same port: refused, naming the key, before it makes its link.
set +e
"$mmprint" sim --pty-link "$work/second.pty" --config "$work/cameras.yaml" --seconds 1 -q > "$work/second.out" 2>&1
code=$?
set -e
[ "$code" = 3 ] || fail "a second sim on port $port exited with $code, not 3"
grep -q "sim.camera.stream_port: 127.0.0.1:$port" "$work/second.out" || fail "the port clash is not named: $(cat "$work/second.out")"
[ ! -e "$work/second.pty" ] || fail "the refused sim made its link"

"$mmprint" print -q "$part" --port "$pty" --config "$work/cameras.yaml" > "$work/print.out" 2>&1 || fail "print --port exited with $?"
kill -TERM "$sim_pid"; wait "$sim_pid" || fail "the simulator exited with $?"

# The print saw through the streams: a pose from (nearly) every pair at 15 a second.
"$py" - "$work/print.out" "$work/sim.out" <<'PY' || fail "the cameras' poses did not reach the estimate"
import re, sys
out, sim = open(sys.argv[1]).read(), open(sys.argv[2]).read()
duration = float(re.search(r"duration\s+([\d.]+) s", out).group(1))
m = re.search(r"cameras\s+([\d ]+) poses from ([\d ]+) frame pairs", out)
poses, pairs = (int(g.replace(" ", "")) for g in m.groups())
fused = int(re.search(r"fusion\s+([\d ]+) poses fused", out).group(1).replace(" ", ""))
served = int(re.search(r"(\d+) frames served", sim).group(1))
print(f"{duration:.1f} s printed: {pairs} pairs read ({pairs / duration:.1f}/s), {poses} poses, "
      f"{fused} fused; the sim served {served} frames")
assert "true platform" not in out, "a print on a port claims to know the true platform"
assert pairs >= 0.8 * 15 * duration, "pairs missing"
assert poses >= 0.95 * pairs and fused >= 0.8 * poses
assert served >= 2 * pairs
PY
"$py" "$checker" truth "$part" "$work/truth.csv" --config "$work/config.yaml" > "$work/check.out" ||
  fail "print --port with the streamed cameras, judged from sim --truth-log: $(grep -E 'FAIL|RESULT' "$work/check.out")"
echo "print --port with the sim's cameras: $(grep -E '^FIGURE' "$work/check.out")"
quoted "print --port with the sim's cameras" "$work/check.out" "${QUOTED_MM:-}" || fail "the figure moved"
rm -rf "$work"
