# Sourced by the mmcheck_*.sh tests: the Python that sees Debian's PyYAML as $py, and exit 77
# (skipped) where the checker ($checker) or PyYAML is not there.
if [ ! -f "$checker" ]; then echo "skipped: no checker at $checker"; exit 77; fi
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if ! "$py" -c 'import yaml' 2>/dev/null; then echo "skipped: PyYAML missing"; exit 77; fi
# quoted NAME CHECKER_OUTPUT QUOTED_MM: the checker's RMS (its FIGURE line) within 25 % of the
# figure the docs quote for it, or of the range LO-HI they quote (nothing to compare when
# QUOTED_MM is empty).
quoted() {
  [ -n "$3" ] || return 0
  local rms
  rms=$(grep -Eo 'FIGURE rms_mm=[0-9.]+' "$2" | grep -Eo '[0-9.]+$')
  # "Q" (one figure) or "LO-HI" (a figure that moves from run to run: real time, two
  # processes): within 25 % of it, or from 25 % below LO to 25 % above HI.
  "$py" -c "import sys; q = '$3'.split('-'); r, lo, hi = float('$rms'), float(q[0]), float(q[-1]); sys.exit(0 if 0.75 * lo <= r <= 1.25 * hi else 1)" || {
    echo "FAIL: $1: the nozzle's RMS is $rms mm, the docs quote $3 mm (more than 25 % apart): quote it anew, or find out why it moved" >&2
    return 1
  }
  echo "$1: $rms mm RMS, the docs quote $3 mm"
}
