#!/usr/bin/python3
"""Side-by-side G-code front-end figures: mmprint against cncjs' gcode-toolpath (npm).

  bench/compare_gcode.py [--build build] [--lines 1000000] [--big-gb 1.0] [--runs 3]

On the same generated file (bench/gen_gcode: perimeters with G2/G3 corners, zig-zag infill,
retractions), it times `mmprint check -q FILE` end to end (process start to exit, best of
--runs) and `node bench/peer/run.js FILE` (gcode-toolpath's own loadFromFile time, best of
--runs); then measures the peak resident memory of `mmprint check` on files from 10 MB to
--big-gb, and the wall time of `mmprint check` on a 10-line file. Prints a Markdown table.
The peer is installed with `npm install` in bench/peer (not a project dependency).
"""
import argparse, json, os, shutil, statistics, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))


PEAK_RSS = None  # bench/peak_rss: Linux keeps the high-water mark across exec, so the
                 # child must be forked from a small process, not from this Python one


def run_measured(cmd):
    """Runs cmd under peak_rss; returns (wall seconds, peak RSS in MiB, exit code)."""
    t0 = time.perf_counter()
    p = subprocess.run([PEAK_RSS] + cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    err = p.stderr.decode(errors='replace')
    if p.returncode != 0:
        sys.exit(f'{" ".join(cmd)} failed ({p.returncode}): {err}')
    kib = int(err.strip().splitlines()[-1].split()[-1])
    return wall, kib / 1024.0, p.returncode


def count_lines(path):
    n = 0
    with open(path, 'rb') as f:
        while chunk := f.read(1 << 20):
            n += chunk.count(b'\n')
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--build', default='build')
    ap.add_argument('--lines', type=int, default=1_000_000)
    ap.add_argument('--big-gb', type=float, default=1.0)
    ap.add_argument('--runs', type=int, default=3)
    a = ap.parse_args()
    mmprint = os.path.join(a.build, 'mmprint')
    gen = os.path.join(a.build, 'bench', 'gen_gcode')
    reader = os.path.join(a.build, 'bench', 'read_gcode')
    global PEAK_RSS
    PEAK_RSS = os.path.join(a.build, 'bench', 'peak_rss')
    for exe in (mmprint, gen, reader, PEAK_RSS):
        if not os.access(exe, os.X_OK):
            sys.exit(f'{exe} not found: build first (cmake -DMMPRINT_BUILD_BENCH=ON)')
    peer_dir = os.path.join(HERE, 'peer')
    if not os.path.isdir(os.path.join(peer_dir, 'node_modules', 'gcode-toolpath')):
        print('installing the peer (npm install in bench/peer) ...', file=sys.stderr)
        subprocess.run(['npm', 'install', '--no-audit', '--no-fund', '--silent'], cwd=peer_dir, check=True)

    tmp = tempfile.mkdtemp(prefix='mmprint_bench_')
    try:
        job = os.path.join(tmp, 'job.gcode')
        subprocess.run([gen, job, str(a.lines)], check=True)
        lines = count_lines(job)
        size_mb = os.path.getsize(job) / 1e6

        ours = min(run_measured([mmprint, 'check', '-q', '--no-review', job])[0] for _ in range(a.runs))
        # The front end alone, as a process: the work gcode-toolpath's loadFromFile does.
        front = min(run_measured([reader, job])[0] for _ in range(a.runs))
        peer_runs, peer_walls = [], []
        for _ in range(a.runs):
            t0 = time.perf_counter()
            out = subprocess.run(['node', os.path.join(peer_dir, 'run.js'), job], check=True,
                                 capture_output=True, text=True).stdout
            peer_walls.append(time.perf_counter() - t0)
            peer_runs.append(json.loads(out.strip().splitlines()[-1]))
        peer = min(r['seconds'] for r in peer_runs)
        peer_wall = min(peer_walls)
        print(f'## G-code front end: {lines:,} lines, {size_mb:.1f} MB (bench/gen_gcode)\n')
        print('| program | time [s] | lines/s | vs gcode-toolpath |')
        print('|---|---|---|---|')
        print(f'| mmprint front end alone (bench/read_gcode, process start to exit) | {front:.3f} | {lines / front / 1e6:.2f} M | {peer / front:.1f}x |')
        print(f'| mmprint check (whole command with its report, process start to exit) | {ours:.3f} | {lines / ours / 1e6:.2f} M | {peer / ours:.1f}x |')
        node = subprocess.run(["node", "--version"], capture_output=True, text=True).stdout.strip()
        print(f'| gcode-toolpath 2.2.0, its loadFromFile alone (node {node}) | {peer:.3f} | {lines / peer / 1e6:.3f} M | 1.0x |')
        print(f'| gcode-toolpath 2.2.0, end to end (node start to exit) | {peer_wall:.3f} | {lines / peer_wall / 1e6:.3f} M | {peer / peer_wall:.2f}x |')
        print(f'\nThe same work (parse + interpret) side by side: mmprint as a whole process is '
              f'{peer / front:.1f}x the peer\'s loadFromFile alone ({peer_wall / front:.1f}x the peer '
              f'end to end); the whole `mmprint check` with its report {peer / ours:.1f}x '
              f'(best of {a.runs} runs each).')

        print('\n## Peak resident memory of `mmprint check`\n')
        print('| file | lines | wall [s] | lines/s | peak RSS [MiB] |')
        print('|---|---|---|---|---|')
        sizes = [10e6, 100e6, a.big_gb * 1e9]
        per_line = os.path.getsize(job) / lines
        for target in sizes:
            n = max(1000, int(target / per_line))
            path = os.path.join(tmp, 'big.gcode')
            subprocess.run([gen, path, str(n)], check=True)
            nl = count_lines(path)
            wall, rss, _ = run_measured([mmprint, 'check', '-q', '--no-review', path])
            print(f'| {os.path.getsize(path) / 1e6:,.0f} MB | {nl:,} | {wall:.2f} | {nl / wall / 1e6:.2f} M | {rss:.1f} |')
            os.remove(path)

        small = os.path.join(tmp, 'ten.gcode')
        with open(small, 'w') as f:
            f.write('G21\nG90\nM83\nG28\nG1 Z0.2 F720\nG1 X10 Y10 F6000\nG1 X20 E1 F1200\n'
                    'G2 X30 Y10 I5 J0 E0.5\nG1 E-0.8 F2100\nM84\n')
        walls = [run_measured([mmprint, 'check', '-q', '--no-review', small])[0] * 1e3 for _ in range(50)]
        print('\n## `mmprint check` of a 10-line file (50 runs)\n')
        print(f'median {statistics.median(walls):.2f} ms, max {max(walls):.2f} ms')
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    main()
