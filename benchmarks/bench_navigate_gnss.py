"""``navigate --gnss`` end to end (issue 19: target <= 2 x ``navigate`` on the same log): the
command on one hour of 100 Hz data after the alignment with 1 Hz GNSS fixes and the largest
state (bench_filter.inputs: the tactical preset with both Gauss-Markov bias triads, recorded in
run.json so that the filter is the matched one), against plain ``navigate --method precise``
(the aided navigator's strapdown method, the floor) and ``navigate`` (the manual method) on
the same log, each a process of its own (read, align, navigate, write nav.csv; the aided one
also filter.csv and updates.csv). The runs alternate, so that a change in the machine's load
touches all alike. Prints medians and the ratios to the floors measured in the same run."""

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_filter import ALIGN_S, ERRORS, inputs

from ins_sim.files import imu_log, tables
from ins_sim.flight import stationary
from ins_sim.sensors.error_model import record

IMU_NAME = "imu-bench.txt"


def write_run(run, log, start, fixes):
    """A run directory: the log as imu-bench.txt with its errors in run.json, and gnss.csv."""
    run.mkdir()
    imu_log.write_log(run / IMU_NAME, log)
    settings = stationary.stationary_settings(start.lat_deg, start.lon_deg, start.alt_m, ALIGN_S)
    settings["sensor_errors"] = {"bench": record(ERRORS, 1, IMU_NAME)}
    tables.write_json(run / "run.json", settings)
    tables.write_csv(run / "gnss.csv", fixes)


def main(repeats=5):
    log, start, fixes = inputs()
    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "hour"
        write_run(run, log, start, fixes)
        base = [sys.executable, "-m", "ins_sim", "navigate", str(run), "--imu", IMU_NAME]
        commands = {
            "navigate (manual)": base,
            "navigate --method precise": [*base, "--method", "precise"],
            "navigate --gnss": [
                *[*base, "--gnss", str(run / "gnss.csv")],
                *["--gnss-sigma-m", "2.1,3.6", "--gnss-vel-sigma-mps", "0.05"],
            ],
        }
        for command in commands.values():
            subprocess.run(command, check=True, capture_output=True)  # fills the numba cache
        times = {name: [] for name in commands}
        for _ in range(repeats):
            for name, command in commands.items():
                t0 = time.perf_counter()
                subprocess.run(command, check=True, capture_output=True)
                times[name].append(time.perf_counter() - t0)
        assert (run / "filter.csv").is_file()
    medians = {name: statistics.median(t) for name, t in times.items()}
    for name, t in times.items():
        print(
            f"{name:26s} median {medians[name]:6.2f} s of {len(t)} runs "
            f"(min {min(t):.2f}, max {max(t):.2f})"
        )
    aided = medians["navigate --gnss"]
    print(
        f"navigate --gnss / navigate --method precise = "
        f"{aided / medians['navigate --method precise']:.2f} (target <= 2); "
        f"/ navigate (manual) = {aided / medians['navigate (manual)']:.2f}"
    )


if __name__ == "__main__":
    main()
