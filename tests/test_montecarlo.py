"""The Monte Carlo on Dask (ins_sim/montecarlo): the same bytes from one local worker, two, and
a real ``dask scheduler`` with two ``dask worker`` processes started here on 127.0.0.1; each
realization is what corrupt_log with the seed (S, k) and the navigator give in this process;
the spread of the errors against the closed forms of white noise at rest within the sampling
bound of N runs; an interrupted run resumed gives the bytes of an uninterrupted one; bad
input is one line.

Sampling bound: the sample standard deviation of N Gaussian draws has a relative standard
error of 1/sqrt(2 (N - 1)); with N = 200 that is 5 %, and the tests allow three of them,
15 %, at each of the two times they check (the chance that a correct model fails one of the
four checks is about 1 %)."""

import json
import math
import os
import subprocess
import sys
import time

import pandas as pd
import pytest
from synth import helmert_g

from ins_sim import cli
from ins_sim.app.montecarlo import monte_carlo
from ins_sim.exceptions import InputError
from ins_sim.files import imu_log, runs, tables
from ins_sim.flight.stationary import write_stationary_run
from ins_sim.inputs import run as run_input
from ins_sim.montecarlo import engine
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import navigate
from ins_sim.scoring.nav_errors import errors as nav_errors
from ins_sim.sensors.error_model import SensorErrors, corrupt_log, errors_from_mapping

pytestmark = pytest.mark.xdist_group("montecarlo")
ALIGN_S = 180.0
N_RUNS = 200
BOUND = 3.0 / math.sqrt(2.0 * (N_RUNS - 1))


@pytest.fixture(scope="module")
def client():
    """One local cluster of two workers for the module's statistics."""
    with engine.client_of(workers=2) as c:
        yield c


def stationary_run(path, nav_s, lat_deg=55.7):
    """A run at rest (level, heading North at the equator tests) with nav_s after alignment."""
    heading = 0.0 if lat_deg == 0.0 else -30.0
    write_stationary_run(path, lat_deg, 37.6, 150.0, heading, 0.0, 0.0, ALIGN_S + nav_s, ALIGN_S)
    return path


def start_cluster(tmp_path):
    """A dask scheduler and two dask workers on 127.0.0.1 on free ports; (address, procs)."""
    scheduler_file = tmp_path / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "cwd": tmp_path}
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "dask",
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(scheduler_file),
            ],
            **quiet,
        )
    ]
    deadline = time.monotonic() + 60.0
    while not scheduler_file.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    for _ in range(2):
        procs.append(
            subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "dask",
                    "worker",
                    "--scheduler-file",
                    str(scheduler_file),
                    "--host",
                    "127.0.0.1",
                    "--nthreads",
                    "1",
                    "--no-dashboard",
                ],
                **quiet,
            )
        )
    from distributed import Client

    address = json.loads(scheduler_file.read_text())["address"]
    with Client(address, timeout=30) as c:
        c.wait_for_workers(2, timeout=60)
    return address, procs


def stop(procs):
    for p in procs:
        p.terminate()
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


@pytest.mark.slow
def test_same_bytes_on_one_worker_two_and_a_real_scheduler(tmp_path, client):
    """--workers 1 on the command line, the module's local cluster of two workers (what
    --workers 2 starts), and a real scheduler with two workers: the same files."""
    run = stationary_run(tmp_path / "run", 20.0)
    common = ["montecarlo", str(run), "--runs", "6", "--seed", "7", "--preset", "tactical"]
    common += ["--quiet", "--no-report"]
    outputs = {label: tmp_path / label for label in ("one", "two", "scheduler")}
    assert cli.main([*common, "--workers", "1", "--out", str(outputs["one"])]) == 0
    errors = errors_from_mapping({"preset": "tactical"}, "test")
    monte_carlo(
        run, 6, errors, seed=7, preset="tactical", out=outputs["two"], client=client, report=False
    )
    procs = []
    try:
        address, procs = start_cluster(tmp_path)
        assert address.startswith("tcp://127.0.0.1:")
        assert cli.main([*common, "--scheduler", address, "--out", str(outputs["scheduler"])]) == 0
    finally:
        stop(procs)
    for name in ("stats.csv", "runs.parquet", "summary.json"):
        reference = (outputs["one"] / name).read_bytes()
        assert (outputs["two"] / name).read_bytes() == reference, name
        assert (outputs["scheduler"] / name).read_bytes() == reference, name
    # realization 4 is corrupt_log with the seed (7, 4), navigated and scored in this process
    ideal = imu_log.read_log(run / runs.IMU_NAME)
    nav = navigate(
        corrupt_log(ideal, errors, (7, 4)),
        run_input.resolve(run).start,
        NavigatorConfig(align_s=ALIGN_S),
    ).frame
    own = nav_errors(tables.read_csv(run / runs.TRUTH_NAME), nav).iloc[-1]
    table = pd.read_parquet(outputs["one"] / "runs.parquet")
    for name in ("north_m", "east_m", "up_m", "v_north_mps", "psi_arcmin"):
        assert table[f"end_{name}"].iloc[4] == own[name]
    stats = pd.read_csv(outputs["one"] / "stats.csv")
    assert stats["north_m_mean"].iloc[-1] == pytest.approx(table["end_north_m"].mean(), abs=1e-4)


NAV_S = 300.0


@pytest.mark.slow
def test_white_noise_alone_at_rest_against_the_closed_forms(tmp_path, client):
    """At the equator, level, heading North: the North accelerometer's white noise drives only
    the North channel and the North gyro's only the East one (no Coriolis coupling at the
    equator, and a North gyro's noise leaves the alignment alone), so one campaign checks
    each noise alone. North, after the alignment's tilt n_mean/g (variance N_a^2/T_a):
    Var dN = N_a^2/T_a ((1 - cos wt)/w^2)^2 + N_a^2 (t/2 - sin(2wt)/(4w))/w^2, w^2 = g/R_N;
    East, the tilt about North a random walk: dE'' + w^2 dE = g int(nu),
    Var dE = R_E^2 N_g^2 (3t/2 - 2 sin(wt)/w + sin(2wt)/(4w)), w^2 = g/R_E."""
    vrw_mpsrh, arw_dprh = 0.05, 0.125
    errors = SensorErrors(accel_vrw_mpsrh=(0, vrw_mpsrh, 0), gyro_arw_dprh=(0, arw_dprh, 0))
    run = stationary_run(tmp_path / "run", NAV_S, lat_deg=0.0)
    result = monte_carlo(run, N_RUNS, errors, seed=3, client=client, step_s=NAV_S / 2, report=False)
    stats = result.stats
    g = helmert_g(0.0, 150.0)
    r_e, r_n = 6378137.0 + 150.0, 6335439.327 + 150.0  # eq. 3.7 at the equator, plus h
    n_a, n_g = vrw_mpsrh / 60.0, math.radians(arw_dprh) / 60.0
    for row in (1, 2):
        t = float(stats["nav_time_s"].iloc[row])
        w = math.sqrt(g / r_n)
        north = math.sqrt(
            n_a**2 / ALIGN_S * ((1 - math.cos(w * t)) / w**2) ** 2
            + n_a**2 * (t / 2 - math.sin(2 * w * t) / (4 * w)) / w**2
        )
        w = math.sqrt(g / r_e)
        east = (
            r_e * n_g * math.sqrt(1.5 * t - 2 * math.sin(w * t) / w + math.sin(2 * w * t) / (4 * w))
        )
        for name, sigma in (("east_m", east), ("north_m", north)):
            assert abs(stats[f"{name}_std"].iloc[row] / sigma - 1.0) < BOUND, (name, t)
            assert stats[f"{name}_std_model"].iloc[row] == pytest.approx(sigma, rel=0.01)


def test_an_interrupted_run_resumes_to_the_same_bytes(tmp_path, client):
    run = stationary_run(tmp_path / "run", 30.0)
    errors = errors_from_mapping({"preset": "consumer"}, "test")
    whole = monte_carlo(
        run, 25, errors, seed=2, out=tmp_path / "whole", client=client, report=False
    )

    out = tmp_path / "resumed"

    def interrupt(done, total):
        """Ctrl-C once a batch of realizations is on disk."""
        if any((tmp_path / ".resumed.batches").rglob("batch-*.npz")):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        monte_carlo(
            run, 25, errors, seed=2, out=out, client=client, progress=interrupt, report=False
        )
    assert not out.exists()
    resumed = monte_carlo(
        run, 25, errors, seed=2, out=out, client=client, resume=True, report=False
    )
    assert resumed.resumed_runs >= 10
    assert (out / "stats.csv").read_bytes() == (whole.out_dir / "stats.csv").read_bytes()
    assert not (tmp_path / ".resumed.batches").exists()
    # a resume with other settings is refused rather than mixed
    with pytest.raises(KeyboardInterrupt):
        monte_carlo(run, 25, errors, seed=2, out=out, client=client, progress=interrupt)
    with pytest.raises(InputError, match="other settings"):
        monte_carlo(run, 25, errors, seed=5, out=out, client=client, resume=True)


def test_a_workers_input_error_comes_back_as_one(tmp_path, client):
    """A realization whose corrupted alignment interval looks like a turn (a white gyro noise
    of 1.7 deg/s in 1 s windows) fails on the worker; the command gets the InputError."""
    run = stationary_run(tmp_path / "run", 10.0)
    noisy = SensorErrors(gyro_arw_dprh=(100.0, 100.0, 100.0))
    with pytest.raises(InputError, match="alignment interval .* the aircraft turns"):
        monte_carlo(run, 2, noisy, client=client, report=False)


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--runs", "1"], "--runs: expected 2 to"),
        (["--runs", "3", "--scheduler", "localhost:8786"], "--scheduler: expected tcp://HOST:PORT"),
        (["--runs", "3", "--workers", "0"], "--workers: expected a positive number"),
        (["--runs", "3", "--gyro-arw-dprh", "1,2"], "--gyro-arw-dprh: expected 3 numbers"),
        (["--runs", "3", "--name", "../x"], "--name: Monte Carlo name"),
    ],
)
def test_bad_input_is_one_line(tmp_path, capsys, flags, message):
    run = stationary_run(tmp_path / "run", 10.0)
    assert cli.main(["montecarlo", str(run), *flags]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("ins_sim: ") and message in err and "\n" not in err
    assert sorted(p.name for p in run.iterdir()) == ["imu.txt", "run.json", "truth.csv"]


def test_an_unrelated_file_is_not_replaced(tmp_path, capsys):
    """files.outputs: a stats.csv the Monte Carlo did not write is refused before any run."""
    run = stationary_run(tmp_path / "run", 10.0)
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    (tmp_path / "mine" / "stats.csv").write_text("mine too")
    assert cli.main(["montecarlo", str(run), "--runs", "3", "--out", str(tmp_path / "mine")]) == 2
    err = capsys.readouterr().err
    assert "holds files this command did not write and would replace: stats.csv" in err
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep"
    assert sorted(os.listdir(tmp_path / "mine")) == ["notes.txt", "stats.csv"]


def test_the_figure_has_one_legend_and_positions_in_km_when_large():
    """Errors made up to reach 15 km in position (a free vertical channel's hour): the
    position panels read in km, the velocities and angles in their own units, and the figure
    has one legend naming each kind of line once, with nothing cut off."""
    import numpy as np
    from matplotlib.legend import Legend

    from ins_sim.analysis.covariance import OUTPUTS
    from ins_sim.montecarlo import page as mc_page
    from ins_sim.montecarlo.realization import ERRORS

    t = np.linspace(0.0, 3600.0, 50)
    ramp = t / t[-1]
    stats = {"nav_time_s": t}
    for name in ERRORS:
        peak = 15000.0 if name.endswith("_m") else 2.0
        suffixes = ("mean", "std", "p95", "mean_model", "std_model") if name in OUTPUTS else ()
        for suffix in suffixes + ("p50", "p95", "p99"):
            stats[f"{name}_{suffix}"] = peak * ramp
    series = np.stack([np.outer(ramp, np.full(len(ERRORS), 1.0e4)) for _ in range(3)])
    fig = mc_page.figure(pd.DataFrame(stats), series, "t")
    labels = {ax.get_ylabel() for ax in fig.axes if ax.get_ylabel()}
    assert {"north position, km", "vertical position, km"} <= labels
    assert "heading psi, arcmin" in labels
    legends = fig.findobj(Legend)
    assert len(legends) == 1
    texts = [t.get_text() for t in legends[0].get_texts()]
    assert len(texts) == len(set(texts)) and "model +-3 sigma" in texts and "runs" in texts
    fig.canvas.draw()
    box = legends[0].get_window_extent(fig.canvas.get_renderer())
    assert box.x0 >= 0 and box.y0 >= 0 and box.x1 <= fig.bbox.x1 and box.y1 <= fig.bbox.y1


def test_the_printed_table_has_one_number_format_a_row():
    """Issue 20's rule for every table: each row's numbers (one unit) share their decimals,
    enough for the row's smallest to keep two significant digits; the dimensionless ratio has
    three; a value that is not finite is "none"."""
    from ins_sim.montecarlo.realization import ERRORS
    from ins_sim.montecarlo.statistics import end_rows

    errors = {
        name: {"mean": [0.0, -0.01447], "std": [0.0, 0.3377], "p95": [0.0, 0.6172]}
        for name in ERRORS
    }
    errors["north_m"].update(std_model=[0.0, 0.35], std_ratio=[0.0, 0.3377 / 0.35])
    errors["east_m"]["std"] = [0.0, float("nan")]
    for entry in errors.values():
        entry["p99"] = [0.0, 1234.5]
    rows = {row[0]: row for row in end_rows({"errors": errors})}
    assert rows["north_m"][2:] == ["-0.014", "0.338", "0.350", "0.965", "0.617", "1234.500"]
    assert rows["east_m"][2:] == ["-0.014", "none", "", "", "0.617", "1234.500"]
