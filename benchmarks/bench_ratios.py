"""The speed ratios of issue 22, each against its floor measured in the same run (medians of
REPEATS runs, every one a process of its own, as a user runs the commands):

- start-up: ``--version`` and ``--help`` against a bare interpreter (``python -c pass``),
  target <= 8x;
- navigate: an hour with truth (cruise-1h), ``--no-report``, against the parse floor, a
  process that imports pandas and reads the same imu.txt and truth.csv with pandas' C reader
  as the readers call it; target <= 2x; the report adds <= 1 s;
- compile once: the first navigate on a fresh numba cache (a temporary NUMBA_CACHE_DIR)
  against the next one on that cache, target <= 2.5x;
- Monte Carlo: 100 tactical realizations of the hour on 2 workers (``--no-report``) against
  the parse floor, target <= 12x.

Each line gives the wall ratio (the target) and the CPU ratio beside it (user and system time
of the command and the processes it waited for), which a machine shared with other work
inflates less. The hour is flown once (scenarios/cruise-1h.yaml, about 40 s of CPU) into
runs/bench-cruise-1h and reused while the scenario file is the same (its digest in
bench-scenario.sha256); every result goes to a temporary folder.
Run: .venv/bin/python benchmarks/bench_ratios.py [--only startup,navigate,...]
"""

import argparse
import hashlib
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "cruise-1h.yaml"
FLIGHT = ROOT / "runs" / "bench-cruise-1h"
STAMP = "bench-scenario.sha256"
REPEATS = 3
STARTUP_REPEATS = 9
MC_RUNS = 100
MC_WORKERS = 2
TARGETS = {"startup": 8.0, "navigate": 2.0, "report_s": 1.0, "compile": 2.5, "montecarlo": 12.0}
PARSE_FLOOR = (
    "import sys, numpy as np, pandas as pd; "
    "pd.read_csv(sys.argv[1], sep=r'\\s+', header=None, skiprows=1, dtype=np.float64, "
    "engine='c'); pd.read_csv(sys.argv[2], engine='c')"
)
"""The parse floor: the two files read by pandas' C reader, as files.imu_log and files.tables
call it, in a process that imports pandas (as navigate must)."""


def _children_cpu_s():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(command, env=None):
    """(wall, CPU) seconds of one run of ``command`` (its output discarded); CPU is the user
    and system time of the process and of the processes it waited for (a Monte Carlo's
    workers), which a machine shared with other work inflates less than the wall time."""
    cpu0, t0 = _children_cpu_s(), time.perf_counter()
    subprocess.run(
        command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=ROOT
    )
    return time.perf_counter() - t0, _children_cpu_s() - cpu0


def wall_s(command, env=None):
    """Wall time of one run of ``command``, s."""
    return timed(command, env)[0]


class Medians:
    """Medians of repeated runs of one command: wall and CPU seconds, and each run's wall."""

    def __init__(self, command=None, repeats=REPEATS, env=None, runs=None):
        runs = [timed(command, env) for _ in range(repeats)] if runs is None else runs
        self.times = [wall for wall, _ in runs]
        self.wall = statistics.median(self.times)
        self.cpu = statistics.median(cpu for _, cpu in runs)

    @classmethod
    def of(cls, runs):
        """Medians of (wall, CPU) pairs already measured."""
        return cls(runs=runs)


def ins_sim(*words):
    return [sys.executable, "-m", "ins_sim", *map(str, words)]


def environment(cache_dir):
    """The environment of the commands: the project first on the path, numba's cache in
    ``cache_dir``."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["NUMBA_CACHE_DIR"] = str(cache_dir)
    return env


def flight(env):
    """The one-hour run folder, flown once and reused while the scenario file is the same."""
    digest = hashlib.sha256(SCENARIO.read_bytes()).hexdigest()
    stamp = FLIGHT / STAMP
    if stamp.is_file() and stamp.read_text().strip() == digest:
        return FLIGHT
    shutil.rmtree(FLIGHT, ignore_errors=True)
    print(f"flying {SCENARIO.name} once into {FLIGHT} ...", flush=True)
    wall_s(ins_sim("fly", SCENARIO, "--quiet", "--out", FLIGHT), env)
    stamp.write_text(digest + "\n")
    return FLIGHT


def show(name, value, floor, target):
    """Print the ratio of two Medians (wall, the target's measure, and CPU beside it)."""
    ratio = value.wall / floor.wall
    verdict = "met" if ratio <= target else "NOT met"
    spread = ", ".join(f"{t:.3f}" for t in value.times)
    print(
        f"{name}: {value.wall:.3f} s / floor {floor.wall:.3f} s = {ratio:.2f}x "
        f"(target <= {target:g}x, {verdict}; runs {spread}); CPU {value.cpu:.3f} s / "
        f"{floor.cpu:.3f} s = {value.cpu / floor.cpu:.2f}x",
        flush=True,
    )
    return ratio


def bench_startup(env):
    bare = Medians([sys.executable, "-c", "pass"], STARTUP_REPEATS, env)
    print(f"bare interpreter (python -c pass): {bare.wall:.3f} s, CPU {bare.cpu:.3f} s", flush=True)
    for words in (["--version"], ["--help"]):
        value = Medians(ins_sim(*words), STARTUP_REPEATS, env)
        show(f"start-up, {' '.join(words)}", value, bare, TARGETS["startup"])


def parse_floor(run, env):
    floor = Medians(
        [sys.executable, "-c", PARSE_FLOOR, run / "imu.txt", run / "truth.csv"], REPEATS, env
    )
    print(
        f"parse floor (pandas' C reader of imu.txt and truth.csv, one process): {floor.wall:.3f} s "
        f"(runs {', '.join(f'{t:.3f}' for t in floor.times)}), CPU {floor.cpu:.3f} s",
        flush=True,
    )
    return floor


def bench_navigate(run, env, floor, tmp):
    out = tmp / "navigate"
    out.mkdir()
    command = ins_sim("navigate", run, "--no-report", "--out", out)
    wall_s(command, env)  # fills the cache of every kernel it uses
    value = Medians(command, REPEATS, env)
    show("navigate, one hour with truth, --no-report", value, floor, TARGETS["navigate"])
    with_report = Medians(ins_sim("navigate", run, "--out", out), REPEATS, env)
    added = with_report.wall - value.wall
    verdict = "met" if added <= TARGETS["report_s"] else "NOT met"
    print(
        f"navigate with the report: {with_report.wall:.3f} s, the report adds {added:.3f} s "
        f"(target <= {TARGETS['report_s']:g} s, {verdict}; runs "
        f"{', '.join(f'{t:.3f}' for t in with_report.times)}); CPU added "
        f"{with_report.cpu - value.cpu:.3f} s",
        flush=True,
    )


def bench_compile(run, tmp):
    """First navigate on a fresh numba cache against the next one on it, REPEATS fresh caches."""
    firsts, nexts = [], []
    for k in range(REPEATS):
        cache = tmp / f"numba-cache-{k}"
        out = tmp / f"compile-{k}"
        out.mkdir()
        env = environment(cache)
        command = ins_sim("navigate", run, "--no-report", "--out", out)
        firsts.append(timed(command, env))
        nexts.append(timed(command, env))
    first, then = Medians.of(firsts), Medians.of(nexts)
    print(
        f"compile once: first navigate on a fresh cache {first.wall:.3f} s, the next "
        f"{then.wall:.3f} s (medians of {REPEATS} fresh caches: firsts "
        f"{', '.join(f'{t:.2f}' for t in first.times)}; nexts "
        f"{', '.join(f'{t:.2f}' for t in then.times)})",
        flush=True,
    )
    show("compile once, first / next", first, then, TARGETS["compile"])


def montecarlo_command(run, n_runs, out):
    return ins_sim(
        "montecarlo",
        run,
        "--runs",
        n_runs,
        "--preset",
        "tactical",
        "--workers",
        MC_WORKERS,
        "--no-report",
        "--quiet",
        "--out",
        out,
    )


def bench_montecarlo(run, env, floor, tmp):
    wall_s(montecarlo_command(run, 2, tmp / "montecarlo-warm"), env)  # fills the cache
    out = tmp / "montecarlo"
    value = Medians(montecarlo_command(run, MC_RUNS, out), REPEATS, env)
    assert json.loads((out / "summary.json").read_text())["runs"] == MC_RUNS
    show(
        f"montecarlo, {MC_RUNS} one-hour tactical realizations on {MC_WORKERS} workers",
        value,
        floor,
        TARGETS["montecarlo"],
    )


BENCHES = ("startup", "navigate", "compile", "montecarlo")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=",".join(BENCHES), help="comma-separated benches")
    chosen = parser.parse_args().only.split(",")
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        env = environment(tmp / "numba-cache")
        if "startup" in chosen:
            bench_startup(env)
        if not set(chosen) & {"navigate", "compile", "montecarlo"}:
            return
        run = flight(env)
        floor = parse_floor(run, env) if {"navigate", "montecarlo"} & set(chosen) else None
        if "navigate" in chosen:
            bench_navigate(run, env, floor, tmp)
        if "compile" in chosen:
            bench_compile(run, tmp)
        if "montecarlo" in chosen:
            bench_montecarlo(run, env, floor, tmp)


if __name__ == "__main__":
    main()
