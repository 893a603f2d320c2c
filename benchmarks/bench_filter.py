"""The aided navigator's speed (issue 19): nav.aided.navigate_aided on one hour of 100 Hz
data with 1 Hz GNSS fixes and the largest state (39: both Gauss-Markov bias triads, the
tactical preset's scale factors and misalignments), with and without the smoother, as a ratio
to the precise navigator's kernel on the same log (targets: the filter <= 1.5 s on one core,
the smoother adding no more than the filter's time). The runs alternate, so that a change in
the machine's load touches all alike. Prints medians."""

import statistics
import time

import numpy as np
import pandas as pd

from ins_sim.flight import stationary
from ins_sim.nav.aided import FilterSettings, GnssNoise, navigate_aided
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.precise import run_precise_kernel
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping

HOUR_S = 3600.0
ALIGN_S = 180.0
ERRORS = errors_from_mapping(
    {
        "preset": "tactical",
        "gyro_bias_instability_dph": [0.5] * 3,
        "gyro_bias_time_s": [300.0] * 3,
        "accel_bias_instability_mps2": [0.002] * 3,
        "accel_bias_time_s": [300.0] * 3,
    },
    "bench_filter",
)


def inputs():
    """(log, start, fixes) of an hour at rest after the alignment, with tactical errors."""
    lat, lon, alt = 55.7, 37.6, 150.0
    log, _ = stationary.stationary(lat, lon, alt, -30.0, 0.45, 0.0, HOUR_S + ALIGN_S)
    log = corrupt_log(log, ERRORS, 1)
    rng = np.random.default_rng(2)
    t = np.arange(1.0, HOUR_S + ALIGN_S, 1.0)
    n = len(t)
    fixes = pd.DataFrame(
        {
            "t_s": t,
            "lat_deg": lat + rng.normal(scale=2e-5, size=n),
            "lon_deg": lon + rng.normal(scale=3e-5, size=n),
            "alt_m": alt + rng.normal(scale=3.6, size=n),
            "v_east_mps": rng.normal(scale=0.05, size=n),
            "v_north_mps": rng.normal(scale=0.05, size=n),
            "v_up_mps": rng.normal(scale=0.05, size=n),
        }
    )
    return log, StartPoint(lat, lon, alt), fixes


def main(repeats=9):
    log, start, fixes = inputs()
    config = NavigatorConfig(method="precise", align_s=ALIGN_S)
    noise = GnssNoise(2.1, 3.6, 0.05)
    n0 = int(ALIGN_S * 100)
    omega = np.radians(log.omega_dps[n0:])
    f = np.ascontiguousarray(log.f_mps2[n0:])
    dt = np.full(len(f), 0.01)
    runs = {
        "precise kernel": lambda: run_precise_kernel(omega, f, dt, np.eye(3), 0.97, 0.65, 150.0, 0),
        "filter": lambda: navigate_aided(log, start, config, fixes, FilterSettings(ERRORS, noise)),
        "filter + smoother": lambda: navigate_aided(
            log, start, config, fixes, FilterSettings(ERRORS, noise, smooth=True)
        ),
    }
    for run in runs.values():
        run()  # compile, or load the cached compiled code
    times = {name: [] for name in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            t0 = time.perf_counter()
            run()
            times[name].append(time.perf_counter() - t0)
    floor = statistics.median(times["precise kernel"])
    for name, values in times.items():
        median = statistics.median(values)
        print(f"{name:20s} median {median:7.3f} s  ({median / floor:5.1f} x the precise kernel)")
    filter_s = statistics.median(times["filter"])
    smoother_s = statistics.median(times["filter + smoother"]) - filter_s
    print(f"smoother alone       {smoother_s:7.3f} s  ({smoother_s / filter_s:5.2f} x the filter)")


if __name__ == "__main__":
    main()
