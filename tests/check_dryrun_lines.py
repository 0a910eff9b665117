#!/usr/bin/env python3
"""Line-by-line check of a `mmprint dry-run` CSV against an independent reading of the G-code.

  check_dryrun_lines.py PART.gcode TRAJ.csv [--config EFFECTIVE.yaml] [--path-mm 0.05]
                        [--e-mm 0.01] [--no-e]

The reference vertices come from the independent checker's ref_path.py (written apart from mmprint),
placed in the world by part.origin and part.yaw. Each row names the G-code line it executes, so every
planned nozzle position (x_d, y_d, z_d) must lie on the path of *that* line: within --path-mm of
the segments from the vertex before the line to the line's last vertex (standing still at the
last vertex for a line that moves nothing). This also holds where a path turns back on itself
(wipes, a nozzle lifted and lowered at one spot), which a nearest-point follower cannot decide.
Then: every line that moves is finished (some row reaches its last vertex), lines never go
back, the filament follows the path (e within --e-mm of the reference's e interpolated at the
row's position along its segment), and the total agrees. Prints one line per check and
`RESULT: ok` or `RESULT: FAIL`; exits 0/1. Standard library + PyYAML.
"""
import argparse, csv, math, os, sys

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get('MMPRINT_SHARED', os.path.join(HERE, '..', '..', 'shared'))
sys.path.insert(0, os.path.join(SHARED, 'checks'))
# The G-code's reading, its placement in the world and the configuration come from mmcheck.py
# beside ref_path.py (written apart from mmprint); only the matching is this file's own.
from mmcheck import FAILS, load_config, reference, report, seg_dist as on_segment  # noqa: E402,E501


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('gcode'); ap.add_argument('csv'); ap.add_argument('--config')
    ap.add_argument('--path-mm', type=float, default=0.05)
    ap.add_argument('--e-mm', type=float, default=0.01)
    ap.add_argument('--no-e', action='store_true', help='skip the filament checks (firmware retraction)')
    a = ap.parse_args()
    cfg = load_config(a.config)
    verts, _ = reference(a.gcode, cfg)
    # Groups of consecutive vertices by line: (line, first index, last index).
    groups = []
    for i, v in enumerate(verts[1:], 1):
        if groups and groups[-1][0] == v[4]:
            groups[-1][2] = i
        else:
            groups.append([v[4], i, i])
    first_line = groups[0][0] if groups else 0

    with open(a.csv, newline='') as f:
        rows = csv.reader(f)
        header = [h.strip() for h in next(rows)]
        col = {h: i for i, h in enumerate(header)}
        g = -1          # current group index; -1: before the first
        reached = True  # the current group's last vertex was reached
        worst = worst_e = 0.0
        worst_at = worst_e_at = None
        back = unfinished = 0
        unfinished_lines = []
        last_line = 0
        n = 0
        e_last = None
        p_prev = None
        for r in rows:
            if not r:
                continue
            line = int(float(r[col['line']]))
            p = (float(r[col['x_d']]), float(r[col['y_d']]), float(r[col['z_d']]))
            e = float(r[col['e']])
            e_last = e
            if line < first_line:
                continue
            n += 1
            if line < last_line:
                back += 1
            last_line = line
            # Move on to the group of this line (or the last one before it: a line that only
            # stands still, such as a dwell, keeps the nozzle at the previous vertex).
            while g + 1 < len(groups) and groups[g + 1][0] <= line:
                # Passing a corner at speed, no sample need fall on the vertex: the chord from
                # the line's last sample to this one must pass it.
                if g >= 0 and not reached and p_prev is not None:
                    reached = on_segment(verts[groups[g][2]][:3], p_prev, p)[0] <= a.path_mm / 1000
                if g >= 0 and not reached:
                    unfinished += 1
                    if len(unfinished_lines) < 5:
                        unfinished_lines.append(groups[g][0])
                g += 1
                lo, hi = groups[g][1], groups[g][2]
                # A group the trajectory skips must move nothing (a zero-length move).
                reached = all(math.dist(verts[k][:3], verts[lo - 1][:3]) <= a.path_mm / 1000
                              for k in range(lo, hi + 1)) if groups[g][0] != line else False
            if g < 0:
                continue
            lo, hi = groups[g][1], groups[g][2]
            if groups[g][0] == line:
                best, be = float('inf'), None
                for k in range(lo, hi + 1):
                    d, t = on_segment(p, verts[k - 1], verts[k])
                    if d < best:
                        best = d
                        e0, e1 = verts[k - 1][3], verts[k][3]
                        if math.dist(verts[k - 1][:3], verts[k][:3]) < 1e-12:
                            be = min(max(e, min(e0, e1)), max(e0, e1))  # filament only: any e between
                        else:
                            be = e0 + t * (e1 - e0)
                if math.dist(p, verts[hi][:3]) <= a.path_mm / 1000:
                    reached = True
            else:  # standing after the group
                best = math.dist(p, verts[hi][:3])
                be = verts[hi][3]
            p_prev = p
            if best > worst:
                worst, worst_at = best, (r[col['t']], line)
            if not a.no_e and be is not None and abs(e - be) > worst_e:
                worst_e, worst_e_at = abs(e - be), (r[col['t']], line)
        if g >= 0 and not reached:
            unfinished += 1
            unfinished_lines.append(groups[g][0])
        # Groups never entered at the end.
        missing = len(groups) - 1 - g
    report(n > 0, 'rows on the G-code', f'{n} rows from line {first_line} on')
    report(worst <= a.path_mm / 1000, 'each row on its own line\'s path',
           f'max {worst * 1e3:.4f} mm (limit {a.path_mm} mm)' + (f' at t={worst_at[0]} line {worst_at[1]}' if worst_at else ''))
    report(back == 0, 'lines in order', f'{back} rows go back to an earlier line')
    report(unfinished == 0 and missing == 0, 'every line finished',
           f'{unfinished} lines not finished {unfinished_lines}, {missing} lines never reached')
    if not a.no_e:
        report(worst_e <= a.e_mm, 'filament follows the path',
               f'max |e - e_ref(position)| {worst_e:.4f} mm (limit {a.e_mm} mm)' + (f' at t={worst_e_at[0]} line {worst_e_at[1]}' if worst_e_at else ''))
        e_ref = verts[-1][3]
        report(e_last is not None and abs(e_last - e_ref) <= max(0.01, 1e-3 * abs(e_ref)),
               'extrusion total', f'{e_last} vs {e_ref:.6f} mm')
    print('RESULT: ok' if not FAILS else f'RESULT: FAIL ({len(FAILS)} checks: {", ".join(FAILS)})')
    sys.exit(1 if FAILS else 0)


if __name__ == '__main__':
    main()
