"""Speed of the Monte Carlo: runs per second of one-hour tactical logs (180 s alignment and an
hour of navigation at rest, made from the formulas) on a local Dask cluster of 1 and 2 workers,
each worker's peak memory, and the scheduler's cost per task; from them, what a cluster of 100
workers would give. Targets: 100 runs in <= 30 s on 2 cores (>= 3 runs/s), >= 1.7x from 1 to
2 workers, <= 500 MB per worker.

Run: .venv/bin/python benchmarks/bench_montecarlo.py  (medians of REPEATS campaigns after a
warm-up campaign that loads the compiled kernels in every worker)."""

import resource
import statistics
import tempfile
import time
from pathlib import Path

from ins_sim.app.montecarlo import monte_carlo
from ins_sim.flight.stationary import write_stationary_run
from ins_sim.montecarlo import engine
from ins_sim.sensors.error_model import errors_from_mapping

N_RUNS = 100
REPEATS = 3
NAV_S = 3600.0
ALIGN_S = 180.0
NOOP_TASKS = 2000
EXTRAPOLATE_WORKERS = 100


def peak_rss_mb():
    """The calling process's peak resident memory, MB: VmHWM of /proc/self/status on Linux
    (ru_maxrss is kept across exec, so a spawned worker would report its parent's at the
    fork), else ru_maxrss."""
    status = Path("/proc/self/status")
    if status.exists():
        for line in status.read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def noop(x):
    return x


def campaign(client, run, errors, n_runs, out):
    """(wall s of the whole call, wall s from the first to the last realization)."""
    marks = []
    t0 = time.perf_counter()
    monte_carlo(
        run,
        n_runs,
        errors,
        seed=1,
        out=out,
        client=client,
        report=False,
        progress=lambda done, total: marks.append(time.perf_counter()),
    )
    return time.perf_counter() - t0, marks[-1] - marks[0]


def main():
    errors = errors_from_mapping({"preset": "tactical"}, "bench")
    with (
        tempfile.TemporaryDirectory() as tmp,
        engine.client_of(workers=1) as one,
        engine.client_of(workers=2) as two,
    ):
        run = Path(tmp) / "hour"
        write_stationary_run(run, 55.7, 37.6, 150.0, -30.0, 0.45, 0.0, ALIGN_S + NAV_S, ALIGN_S)
        clients = {1: one, 2: two}
        timings = {1: ([], []), 2: ([], [])}
        for workers, client in clients.items():
            campaign(client, run, errors, 2 * workers, Path(tmp) / "warm")
        # alternate the two clusters, so that a change of the machine's load hits both alike
        for k in range(REPEATS):
            for workers, client in clients.items():
                wall, span = campaign(client, run, errors, N_RUNS, Path(tmp) / f"mc{workers}{k}")
                timings[workers][0].append(wall)
                timings[workers][1].append(span)
        results = {}
        for workers, client in clients.items():
            wall, span = (statistics.median(x) for x in timings[workers])
            memory = client.run(peak_rss_mb)
            results[workers] = (wall, span)
            print(
                f"{workers} worker(s): {N_RUNS} one-hour tactical runs in {wall:.1f} s "
                f"({N_RUNS / wall:.2f} runs/s end to end; realizations alone {span:.1f} s, "
                f"{N_RUNS / span:.2f} runs/s), medians of {REPEATS}; peak memory per worker "
                + ", ".join(f"{mb:.0f} MB" for mb in memory.values())
            )
        times = []
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            two.gather(two.map(noop, range(NOOP_TASKS), pure=False))
            times.append((time.perf_counter() - t0) / NOOP_TASKS)
        overhead = statistics.median(times)
    speedup = results[1][0] / results[2][0]
    per_run_s = results[1][1] / N_RUNS
    print(f"speed-up from 1 to 2 workers: {speedup:.2f}x (target >= 1.7x)")
    print(
        f"scheduler cost per task: {overhead * 1e3:.2f} ms (median of {REPEATS} x {NOOP_TASKS} "
        "no-op tasks on 2 workers, client, scheduler and workers on this machine)"
    )
    rate = min(EXTRAPOLATE_WORKERS / per_run_s, 1.0 / overhead)
    print(
        f"extrapolation: one run costs {per_run_s:.3f} s of a worker; {EXTRAPOLATE_WORKERS} "
        f"workers would do {EXTRAPOLATE_WORKERS / per_run_s:.0f} runs/s, the scheduler "
        f"dispatches at most {1.0 / overhead:.0f} tasks/s: about {rate:.0f} runs/s, 1000 "
        f"runs in {1000 / rate:.1f} s"
    )


if __name__ == "__main__":
    main()
