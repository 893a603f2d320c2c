"""``warmup``: compile the numerical kernels (numba) into numba's cache ahead of time, by running
the commands that use them on a small run at rest in a temporary folder: ``navigate`` by both
methods, ``corrupt``, ``gnss``, the aided ``navigate`` with the smoother, and a Monte Carlo of
two realizations with and without the filter on one worker. Every kernel is so compiled for the
very argument types the commands pass it; a later run loads it instead of compiling it, and a
warmup on a full cache compiles nothing (docs/conventions.md, "Compiled kernels and speed")."""

import sys
import tempfile
import time
from pathlib import Path

from ins_sim.app import corrupt, gnss, montecarlo, navigate, stationary
from ins_sim.app.outcome import Outcome
from ins_sim.nav.config import Method, NavigatorConfig

START = {"lat_deg": 55.7, "lon_deg": 37.6, "alt_m": 150.0}
"""The point of the run at rest (deg, deg, m above the ellipsoid), the stationary command's
default."""
ATTITUDE_DEG = {"psi_deg": -30.0, "theta_deg": 0.45, "gamma_deg": 0.0}
ALIGN_S = 180.0
"""The alignment interval of the run at rest, s (the default)."""
DURATION_S = 200.0
"""The length of the run at rest, s: the alignment and 20 s of navigation."""
PRESET = "tactical"
"""The filter's IMU model, and with MARKOV_ERRORS the sensor errors of the corrupted log and
of the Monte Carlo."""
MARKOV_ERRORS = {"gyro_bias_instability_dph": (0.1, 0.1, 0.1), "gyro_bias_time_s": (300.0,) * 3}
"""A Gauss-Markov gyro bias beside the preset's errors, which no preset has, for the sensor
error model's compiled Markov process."""
MONTE_CARLO_RUNS = 2
"""Realizations of each Monte Carlo (the least it runs)."""


def cache_files(since_s=None):
    """numba's cache files (*.nbc, one a compiled signature) of the ins_sim kernels loaded in
    this process, those written at or after the time ``since_s`` (time.time(), s) if given."""
    from numba.core.registry import CPUDispatcher

    folders = {
        Path(value._cache.cache_path)
        for name, module in list(sys.modules.items())
        if name.startswith("ins_sim.")
        for value in list(vars(module).values())
        if isinstance(value, CPUDispatcher)
    }
    found = [p for folder in folders if folder.is_dir() for p in folder.glob("*.nbc")]
    return [p for p in found if since_s is None or p.stat().st_mtime >= since_s]


def warmup():
    """Run every command that compiles a kernel on a run at rest in a temporary folder (the
    Monte Carlo on one local worker process); return (compiled, held, seconds): the cache
    files written by this warmup and by its worker, those the cache holds in all, and the wall
    time it took."""
    from ins_sim.sensors.error_model import errors_from_mapping
    from ins_sim.sensors.gnss import GnssSettings

    t0 = time.time()
    errors = errors_from_mapping({"preset": PRESET, **MARKOV_ERRORS}, "warmup")
    with tempfile.TemporaryDirectory(prefix="ins-sim-warmup-") as name:
        run = Path(name) / "rest"
        stationary.run(run, **START, **ATTITUDE_DEG, duration_s=DURATION_S, align_s=ALIGN_S)
        navigate.run(run, report=False)
        precise = NavigatorConfig(method=Method.PRECISE)
        navigate.run(run, config=precise, name="precise", report=False)
        corrupt.run(run, errors=errors, name=PRESET, preset=PRESET)
        gnss.run(run, settings=GnssSettings())
        navigate.run(
            run,
            imu=f"imu-{PRESET}.txt",
            gnss="gnss",
            imu_model=PRESET,
            smooth=True,
            name="aided",
            report=False,
        )
        for label, settings in (("free", None), ("aided", GnssSettings())):
            montecarlo.run(
                run,
                n_runs=MONTE_CARLO_RUNS,
                errors=errors,
                preset=PRESET,
                name=label,
                workers=1,
                report=False,
                gnss_settings=settings,
            )
    return len(cache_files(t0)), len(cache_files()), time.time() - t0


def run():
    """The ``warmup`` command: compile what numba's cache lacks and say how much it did."""
    compiled, held, took_s = warmup()
    if compiled:
        line = f"compiled {compiled} kernel signatures into numba's cache in {took_s:.1f} s"
    else:
        line = f"numba's cache already held every kernel; nothing compiled ({took_s:.1f} s)"
    return Outcome([line, f"numba's cache holds {held} kernel signatures of ins_sim"])
