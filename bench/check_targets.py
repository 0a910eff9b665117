#!/usr/bin/env python3
"""Runs a Google Benchmark program briefly and checks its design targets (docs/performance.md).

  check_targets.py BENCH_BINARY TARGET...   with TARGET one of
      NAME:counter<=VALUE   NAME:counter>=VALUE     a counter of benchmark NAME (lines/s, ...)
      NAME:time<=VALUE                              its real time per iteration [ns]
      NAME:faster_than:OTHER>=RATIO                 OTHER's real time over NAME's

The timings of the project's figures are the benchmark runs in docs/performance.md (side by
side with their peers, on one machine); this checks only the design targets, which sit far
enough from what was measured that a slower machine still meets them (a slower machine that
misses one has found something). Exit 1 when a target is missed, 2 when the benchmark fails.
"""
import json
import os
import re
import subprocess
import sys
import tempfile


def main():
    binary, targets = sys.argv[1], sys.argv[2:]
    names = sorted({t.split(':')[0] for t in targets} |
                   {m.group(1) for t in targets for m in [re.search(r':faster_than:(\w+)', t)] if m})
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, 'run.json')
        run = subprocess.run([binary, '--benchmark_out_format=json', '--benchmark_out=' + out,
                              '--benchmark_min_time=0.2',
                              '--benchmark_filter=^(' + '|'.join(names) + ')(/.*)?$'],
                             capture_output=True, text=True)
        if run.returncode != 0:
            print(run.stdout, run.stderr, file=sys.stderr)
            return 2
        benchmarks = json.load(open(out))['benchmarks']
    results = {}
    for b in benchmarks:
        scale = {'ns': 1, 'us': 1e3, 'ms': 1e6, 's': 1e9}[b.get('time_unit', 'ns')]
        b['real_ns'] = b['real_time'] * scale
        results[b['name'].split('/')[0]] = b
    ok = True
    for t in targets:
        m = re.fullmatch(r'(\w+):(faster_than:(\w+)|time|[\w/.]+)(<=|>=)([0-9.e+-]+)', t)
        if not m:
            print(f'check_targets: bad target {t!r}', file=sys.stderr)
            return 2
        name, what, other, op, bound = m.group(1), m.group(2), m.group(3), m.group(4), float(m.group(5))
        if name not in results or (other and other not in results):
            print(f'check_targets: {t}: the benchmark did not run', file=sys.stderr)
            return 2
        if other:
            value, label = results[other]['real_ns'] / results[name]['real_ns'], f'{name} against {other}'
        elif what == 'time':
            value, label = results[name]['real_ns'], f'{name} [ns]'
        else:
            value, label = results[name][what], f'{name} {what}'
        met = value <= bound if op == '<=' else value >= bound
        ok = ok and met
        print(f'{label:<52} {value:>14.4g} {op} {bound:<10g} {"" if met else "MISSED"}')
    print('targets:', 'met' if ok else 'NOT met')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
