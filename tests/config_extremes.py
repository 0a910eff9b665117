#!/usr/bin/python3
"""config_extremes.py MMPRINT PART CONFIG WORKDIR [KEY-PREFIX ...]

Every number of every configuration key, one at a time, at either end of the range it is read
in (`mmprint config keys --tsv`; a minimum that is itself refused is approached as 1e-300 above
it — the issue's limits of 1e-300), over CONFIG. Each value the configuration accepts must be
one the runtime can live with: `dry-run` and `print --sim --fast` of PART end in time (60 s
each, for a part of 16 s; CONFIG_EXTREMES_TIMEOUT sets it) with an exit status the README
documents (0, 1, 2, 3 or 4 — never an internal error, a crash or a signal) and, when not 0, one
message on standard error; the CSV holds the rows its summary reports, each under 512 bytes
(the job itself is bounded by gcode.max_job_duration); and, for a key of the host's own tuning
(TUNING below), a print that reports success has kept the nozzle within 5 mm of the plan while
extruding. A value refused must be refused by `config check` with a message naming a key.
With KEY-PREFIX, only the keys beginning with one of them.

Prints one line a value tried, and a summary; exits 1 naming each value the runtime cannot
live with.
"""
import functools
import json
import os
import re
import subprocess
import sys
import time

# s a command; the part is 16 s of printing, 100 m away 10 s of computing (the sanitizers'
# build sets more)
TIMEOUT = float(os.environ.get("CONFIG_EXTREMES_TIMEOUT", 60))
# CONFIG_EXTREMES_COMMANDS=dry-run: config check and dry-run only — the sanitizers' build,
# where print --sim of 321 values (the cameras' among them) takes most of an hour; the
# Release build runs both.
COMMANDS = os.environ.get("CONFIG_EXTREMES_COMMANDS", "dry-run,print").split(",")
MAX_ROW = 512         # bytes a CSV row, at most (about 170 written)
MAX_ERROR_MM = 5.0    # the worst tracking a print may call a success with
DOCUMENTED = {0, 1, 2, 3, 4}  # 4: a print fault (its tolerance missed, a following error)
# The keys of the host's own making — its limits, controllers, planner, G-code reading and the
# boards' settings it writes — which no value in range may turn into a bad print called a
# success. The others describe the robot (geometry, platform, drive, motor, dynamics, the
# cameras) or the simulated one's flaws (sim): a robot described wrongly, or built badly,
# prints badly by its nature, and only the checks above apply to them. So does the part's
# place (part.origin, platform.initial_pose): a part metres away is reached on odometry,
# whose drift grows with the way driven (without cameras 14 mm at 2 m, 377 mm at 10 m).
TUNING = ("limits.", "control.", "motion.", "gcode.", "part.yaw", "print_head.",
          "md25.regulation", "md25.acceleration", "md25.timeout")


def keys(mmprint):
    out = subprocess.run([mmprint, "config", "keys", "--tsv"], check=True, capture_output=True,
                         text=True).stdout.splitlines()
    head = out[0].split("\t")
    for line in out[1:]:
        row = dict(zip(head, line.split("\t")))
        if row["kind"] in ("number", "integer"):
            yield row


def extremes(row):
    lo, hi = float(row["min"]), float(row["max"])
    if row["min_open"] == "1":
        lo = lo + 1e-300 if lo == 0 else lo + abs(lo) * 1e-12
        if row["kind"] == "integer":
            lo = float(int(lo) + 1)
    return [("min", lo), ("max", hi)]


def nest(key, value, base):
    cfg = json.loads(json.dumps(base))
    node = cfg
    parts = key.split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {})
    node[parts[-1]] = value
    return cfg


def csv_fault(csv, summary):
    """What is wrong with a dry-run's CSV against its summary's "(N rows at R Hz)", or None:
    the job's rows and no more, each of a bounded size — the CSV is as large as the job."""
    m = re.search(r"\(([0-9 ]+) rows at", summary)
    if not m:
        return f"dry-run said no rows: {summary.strip()[-200:]}"
    said = int(m.group(1).replace(" ", ""))
    with open(csv, "rb") as f:
        rows = sum(1 for _ in f) - 1
    size = os.path.getsize(csv)
    if rows != said:
        return f"dry-run wrote {rows} rows, its summary says {said}"
    if size > (rows + 1) * MAX_ROW:
        return f"dry-run wrote {size} bytes for {rows} rows"
    return None


def run(cmd, cwd):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT)
        return p.returncode, p.stdout, p.stderr, time.monotonic() - t0
    except subprocess.TimeoutExpired:
        return None, "", "", time.monotonic() - t0


print = functools.partial(print, flush=True)  # a line as each value is done


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    mmprint, part, base_file, work = (os.path.abspath(a) for a in sys.argv[1:5])
    prefixes = sys.argv[5:]
    import yaml  # Debian's python3-yaml (scripts/setup.sh)
    with open(base_file) as f:
        base = yaml.safe_load(f) or {}
    os.makedirs(work, exist_ok=True)
    # A copy of the part: a print that stops early leaves PART.resume beside it.
    import shutil
    part = shutil.copy(part, os.path.join(work, os.path.basename(part)))
    faults, tried, refused = [], 0, 0
    for row in keys(mmprint):
        key = row["key"]
        if prefixes and not any(key.startswith(p) for p in prefixes):
            continue
        count = int(row["count"])
        default = [float(v) for v in row["value"].split()]
        vision = key.startswith(("vision.", "sim.camera."))
        for element in range(count):
            for end, v in extremes(row):
                value = list(default)
                value[element] = v
                shown = value[0] if count == 1 else value  # 640.0 reads as an integer too
                name = key if count == 1 else f"{key}[{element}]"
                cfg_path = os.path.join(work, "case.yaml")
                with open(cfg_path, "w") as f:
                    json.dump(nest(key, shown, base), f)
                tried += 1
                rc, _, err, _ = run([mmprint, "config", "check", cfg_path], work)
                if rc != 0:
                    refused += 1
                    # Its own range, or a rule that ties it to another key: named either way.
                    if rc not in DOCUMENTED or not re.search(r"error: [a-z_]+\.[a-z_.]+(\[\d+\])?:", err):
                        faults.append(f"{name} = {v:g}: config check exited {rc}: {err.strip()}")
                    print(f"{name} = {v:.6g}: refused ({err.strip().splitlines()[0][:110]})")
                    continue
                csv = os.path.join(work, "case.csv")
                results = []
                for what, cmd in (
                        ("dry-run", [mmprint, "dry-run", part, "--config", cfg_path, "-o", csv]),
                        ("print", [mmprint, "print", part, "--config", cfg_path, "--sim", "--fast",
                                   "-q"] + ([] if vision else ["--no-vision"]))):
                    if what not in COMMANDS:
                        continue
                    rc, out, err, took = run(cmd, work)
                    fault = None
                    if rc is None:
                        fault = f"{what} ran past {TIMEOUT} s"
                    elif rc not in DOCUMENTED:
                        fault = f"{what} exited {rc}: {err.strip()[-300:]}"
                    elif rc != 0 and not err.strip():
                        fault = f"{what} exited {rc} without a message"
                    elif what == "dry-run" and rc == 0:
                        fault = csv_fault(csv, out)
                    elif what == "print" and rc == 0 and key.startswith(TUNING):
                        m = re.search(r"while extruding rms [0-9.]+ mm, p95 [0-9.]+ mm, max ([0-9.]+) mm",
                                      out)
                        if not m:
                            fault = f"print said no tracking: {out.strip()[-200:]}"
                        elif float(m.group(1)) > MAX_ERROR_MM:
                            fault = f"print exited 0 with the nozzle {m.group(1)} mm off the plan"
                    if fault:
                        faults.append(f"{name} = {v:g}: {fault}")
                    results.append(f"{what} {rc} in {took:.1f} s" +
                                   (f" ({err.strip().splitlines()[-1][:80]})" if rc and err.strip() else ""))
                if os.path.exists(csv):
                    os.remove(csv)
                print(f"{name} = {v:.6g}: " + "; ".join(results))
    if os.path.exists(os.path.join(work, "case.yaml")):
        os.remove(os.path.join(work, "case.yaml"))
    if not prefixes and (tried < 300 or refused == 0 or refused == tried):
        faults.append(f"{tried} values tried, {refused} refused: `config keys --tsv` gave too few "
                      "keys, or none was run")
    print(f"{tried} values tried at the ends of their ranges, {refused} refused by config check, "
          f"{tried - refused} run; {len(faults)} the runtime cannot live with")
    for f in faults:
        print("FAIL:", f)
    sys.exit(1 if faults else 0)


if __name__ == "__main__":
    main()
