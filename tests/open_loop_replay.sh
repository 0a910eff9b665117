#!/bin/bash
# open_loop_replay.sh MMPRINT PLAN WORKDIR: the host's motor model against the plant's, with
# no feedback to hide a difference — a dry run of the joint plan replayed, byte for byte and in
# real time, to `mmprint sim`, whose truth log says what the robot really did. With the
# default flaws the platform's travel and the revolute joint's peak must come within 3 % of
# the plan, the vertical leadscrew's peak and end within 0.5 mm.
set -euo pipefail
mmprint=$1 plan=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
. "$(dirname "$0")/link_sim.sh"

"$mmprint" dry-run -q "$plan" -o "$work/plan.csv" > /dev/null
duration=$(tail -n 1 "$work/plan.csv" | cut -d, -f1)
sim_seconds=$(/usr/bin/python3 -c "print(int($duration) + 10)")
start_sim replay
"$mmprint" replay -q "$work/plan.csv" --port "$pty" > "$work/replay.out" 2>&1 || fail "replay exited with $?"
stop_sim

# The robot starts where the configuration puts it, the plan where its file does: both are
# compared by what they moved from their starts.
/usr/bin/python3 - "$work/plan.csv" "$work/replay.truth.csv" <<'PY' || fail "the replay did not follow the plan"
import csv, math, sys

def columns(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}

plan, true = columns(sys.argv[1]), columns(sys.argv[2])

def travel(d):
    return math.hypot(d['x_q'][-1] - d['x_q'][0], d['y_q'][-1] - d['y_q'][0])

def peak(d, key):
    return max(v - d[key][0] for v in d[key])

def end(d, key):
    return d[key][-1] - d[key][0]

travel_ratio = travel(true) / travel(plan)
rot_ratio = peak(true, 'rot_q') / peak(plan, 'rot_q')
z_peak = abs(peak(true, 'z_q') - peak(plan, 'z_q'))
z_end = abs(end(true, 'z_q') - end(plan, 'z_q'))
print(f"platform travel {travel(true) * 1e3:.2f} mm for the plan's {travel(plan) * 1e3:.2f} mm "
      f"({100 * (travel_ratio - 1):+.2f} %)")
print(f"rot_q peak {peak(true, 'rot_q'):.4f} rad for {peak(plan, 'rot_q'):.4f} ({100 * (rot_ratio - 1):+.2f} %)")
print(f"z_q peak {z_peak * 1e3:.3f} mm and end {z_end * 1e3:.3f} mm off the plan's")
print(f"FIGURE travel_pct={100 * (travel_ratio - 1):.3f} rot_peak_pct={100 * (rot_ratio - 1):.3f} "
      f"z_peak_mm={z_peak * 1e3:.3f} z_end_mm={z_end * 1e3:.3f}")
ok = abs(travel_ratio - 1) <= 0.03 and abs(rot_ratio - 1) <= 0.03 and z_peak <= 0.5e-3 and z_end <= 0.5e-3
sys.exit(0 if ok else 1)
PY
