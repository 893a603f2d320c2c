"""Scoring, plotting and writing the result set of a one-hour run (360 000 samples at 100 Hz):
errors.csv, summary.json, report.html, report.png, nav.csv and the manifest from truth and
navigation in memory, pinned to one core (target <= 3 s for the scoring files; nav.csv adds
about 0.3 s). Prints the median of several runs."""

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from circle import circle_truth

from ins_sim.app.navigate import NavigationResult, write_results
from ins_sim.inputs.run import NavigateInput
from ins_sim.nav.alignment import Alignment
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import Navigation
from ins_sim.nav.start import StartPoint
from ins_sim.scoring.nav_errors import score

DURATION_S = 3600.0


def one_hour(out_dir):
    """(NavigateInput, Navigation, truth) of a circling flight and a navigation drifting from it."""
    truth = circle_truth(55.7, 37.6, 3000.0, 8000.0, 200.0, DURATION_S, t0_s=180.0)
    nav = truth.drop(columns="phase").copy()
    tau = nav["t_s"].to_numpy() - nav["t_s"].iloc[0]
    nav["lat_deg"] += 1e-6 * np.sin(tau / 800.0)
    nav["alt_m"] += 0.5 * np.expm1(tau / 600.0)
    nav["v_north_mps"] += 1e-3 * np.cos(tau / 800.0)
    nav["psi_deg"] = (nav["psi_deg"] + 1e-5 * tau + 180.0) % 360.0 - 180.0
    settings = {
        "scenario": "circle (synthetic)",
        "aircraft": None,
        "start": {"lat_deg": 55.7, "lon_deg": 37.6},
        "align_s": 180.0,
        "sensor_errors": None,
    }
    inp = NavigateInput(
        imu_path=Path(out_dir) / "imu.txt",
        truth_path=Path(out_dir) / "truth.csv",
        settings=settings,
        out_dir=Path(out_dir),
        start=StartPoint(55.7, 37.6, 3000.0),
        align_s=180.0,
        rate_hz=100.0,
    )
    alignment = Alignment(
        L=np.eye(3),
        psi_rad=0.0,
        theta_rad=0.0,
        gamma_rad=0.0,
        lat_est_rad=0.97,
        omega_mean_radps=np.zeros(3),
        f_mean_mps2=np.zeros(3),
        n_samples=18000,
    )
    return (
        inp,
        Navigation(alignment=alignment, frame=nav, config=NavigatorConfig(align_s=180.0)),
        truth,
    )


def bench(repeats=5):
    with tempfile.TemporaryDirectory() as tmp:
        inp, result, truth = one_hour(tmp)
        scored = score(truth, result.frame, inp.truth_path)
        write_results(NavigationResult(inp, result, scored))  # warms the caches
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            scored = score(truth, result.frame, inp.truth_path)
            written = write_results(NavigationResult(inp, result, scored))
            times.append(time.perf_counter() - t0)
        sizes = {path.name: path.stat().st_size for path in written}
    return statistics.median(times), times, sizes


if __name__ == "__main__":
    median, times, sizes = bench()
    print(
        f"scoring + plots + report of a one-hour run ({int(DURATION_S * 100)} samples), one core: "
        f"median {median:.2f} s of {len(times)} runs (min {min(times):.2f}, max {max(times):.2f}); "
        f"target <= 3 s; files {sizes}",
        file=sys.stdout,
    )
