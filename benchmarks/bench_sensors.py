"""Speed of the sensor error model and of the navigator's vertical modes on one hour at 100 Hz.

Run: .venv/bin/python benchmarks/bench_sensors.py  (prints the median of REPEATS runs, after
one warm-up run that compiles the numba kernels)."""

import statistics
import time

from ins_sim.files.imu_log import format_log
from ins_sim.flight import stationary
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.altimeter import Altimeter, altimeter_m
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping

REPEATS = 5
DURATION_S = 3600.0
ALIGN_S = 180.0


def median_s(action):
    action()
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        action()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    log, truth = stationary.stationary(55.7, 37.6, 150.0, -30.0, 0.45, 0.0, ALIGN_S + DURATION_S)
    every_term = errors_from_mapping(
        {
            "preset": "consumer",
            "gyro_bias_dph": [1, 2, 3],
            "accel_bias_mps2": [1e-3, 0, 0],
            "gyro_bias_instability_dph": [10] * 3,
            "gyro_bias_time_s": [300] * 3,
            "gyro_rrw_dphrh": [1] * 3,
            "accel_bias_instability_mps2": [1e-4] * 3,
            "accel_bias_time_s": [300] * 3,
            "accel_rrw_mps2rh": [1e-4] * 3,
        },
        "bench",
    )
    samples = len(log)
    print(
        f"log: {samples} samples ({(ALIGN_S + DURATION_S) / 3600:.2f} h at 100 Hz); median of "
        f"{REPEATS} runs"
    )
    t = median_s(lambda: corrupt_log(log, every_term, seed=1))
    print(f"corrupt_log, every term on:        {t:.3f} s  ({samples / t / 1e6:.1f} M samples/s)")
    corrupted = corrupt_log(log, every_term, seed=1)
    print(f"format_log of the corrupted log:   {median_s(lambda: format_log(corrupted)):.3f} s")
    heights = altimeter_m(truth, log.t_s, Altimeter(noise_m=1.0, seed=1))
    start = StartPoint(55.7, 37.6, 150.0)
    for mode in ("free", "baro2", "baro3"):
        t = median_s(
            lambda mode=mode: navigate(
                corrupted,
                start,
                NavigatorConfig(align_s=ALIGN_S, vertical=mode),
                altimeter_m=heights,
            )
        )
        print(
            f"navigate --vertical {mode:5s}:         {t:.3f} s  ({samples / t / 1e6:.2f} M "
            "samples/s)"
        )


if __name__ == "__main__":
    main()
