#!/usr/bin/env python3
"""check_dryrun_lines.py must fail where it should: a good CSV passes, and each corruption of
it — a row pushed 0.2 mm off its line, rows skipped (a line left unfinished), a line number
going back, filament out of step with the path — fails with the check that names it.

  check_dryrun_lines_selftest.py MMPRINT PART.gcode WORKDIR
"""
import os, subprocess, sys

mmprint, part, work = sys.argv[1:4]
here = os.path.dirname(os.path.abspath(__file__))
shared = os.environ.get('MMPRINT_SHARED', os.path.join(here, '..', '..', 'shared'))
if not os.path.isfile(os.path.join(shared, 'checks', 'ref_path.py')):
    print(f'skipped: no ref_path.py under {shared}/checks')
    sys.exit(77)
try:
    import yaml  # noqa: F401
except ImportError:
    print('skipped: PyYAML missing')
    sys.exit(77)
checker = os.path.join(here, 'check_dryrun_lines.py')
os.makedirs(work, exist_ok=True)
good = os.path.join(work, 'selftest_good.csv')
cfg = os.path.join(work, 'selftest.yaml')
with open(cfg, 'w') as f:
    f.write(subprocess.run([mmprint, 'config', 'show'], capture_output=True, text=True, check=True).stdout)
subprocess.run([mmprint, 'dry-run', '-q', part, '-o', good], check=True, stdout=subprocess.DEVNULL)
with open(good) as f:
    lines = f.read().splitlines()
header = lines[0].split(',')
col = {h: i for i, h in enumerate(header)}
rows = [r.split(',') for r in lines[1:]]


def run(rows_, name):
    path = os.path.join(work, f'selftest_{name}.csv')
    with open(path, 'w') as f:
        f.write(','.join(header) + '\n')
        for r in rows_:
            f.write(','.join(r) + '\n')
    p = subprocess.run([sys.executable, checker, part, path, '--config', cfg], capture_output=True, text=True)
    os.remove(path)
    return p.returncode, p.stdout


failures = 0


def expect(ok_expected, rows_, name, check):
    global failures
    code, out = run(rows_, name)
    fails = [l for l in out.splitlines() if l.startswith('FAIL')]
    if ok_expected:
        good_ = code == 0
    else:
        good_ = code != 0 and any(check in l for l in fails)
    print(('ok    ' if good_ else 'WRONG ') + name + (': ' + '; '.join(fails) if fails else ''))
    failures += 0 if good_ else 1


expect(True, rows, 'unchanged', '')
mid = len(rows) // 2
# A row 0.2 mm off its path.
bad = [r[:] for r in rows]
bad[mid][col['x_d']] = repr(float(bad[mid][col['x_d']]) + 2e-4)
expect(False, bad, 'off_path', "own line's path")
# A stretch of rows missing: the lines in it are never finished (or the jump leaves the path).
lo = next(i for i in range(mid, len(rows)) if rows[i][col['line']] != rows[mid][col['line']])
cut = rows[:lo - 3] + [r for r in rows[lo + 300:]]
expect(False, cut, 'rows_missing', 'every line finished')
# A line number going back.
bad = [r[:] for r in rows]
bad[mid + 1][col['line']] = str(int(bad[mid][col['line']]) - 5)
expect(False, bad, 'line_back', 'lines in order')
# Filament ahead of the nozzle.
bad = [r[:] for r in rows]
bad[mid][col['e']] = repr(float(bad[mid][col['e']]) + 0.05)
expect(False, bad, 'e_ahead', 'filament follows the path')
os.remove(good)
sys.exit(1 if failures else 0)
