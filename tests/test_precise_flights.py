"""The ideal logs of takeoff, turns and cruise-1h (cut to 600 s of flight) navigated from the
truth start with JSBSim's gravity: the precise method stays within bounds far below the
manual's, and ``navigate --init truth`` starts on the truth row.

From the truth there is no alignment error; what is left is the method's own. The bounds carry
a margin of about three over what was measured on jsbsim 1.3.3. The flights' logs hold exact
increments (run.json imu.increments, docs/jsbsim.md), which already contain the coning and
sculling terms: the precise method reads that from run.json and leaves them out. Taken as an
integrating IMU's log instead, ``turns`` ends 0.286 m off, the coning term counted twice
(docs/algorithms.md, "The project's log and the coning term")."""

import numpy as np
import pytest
from flights import flown

from ins_sim import cli
from ins_sim.files import imu_log, tables
from ins_sim.files.tables import NAV_COLUMNS, match_times
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import position_errors_m
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint
from ins_sim.report import page
from ins_sim.scoring import compare

BOUNDS = {
    # scenario: (horizontal m, vertical m, velocity m/s) of the precise method from truth;
    # measured: precise | manual from the same start
    "takeoff": (0.02, 0.005, 1e-5),  # 5.2 mm, 1.1 mm, 3.0e-6 m/s | 1.53 m, 0.43 m after 392 s
    "turns": (0.03, 0.05, 1.5e-4),  # 9.3 mm, 16 mm, 3.6e-5 m/s | 6.2 m, 2.9 m after 1413 s
    "cruise-1h": (0.02, 0.005, 1e-5),  # 5.2 mm, 1.4 mm, 3.4e-6 m/s | 2.9 m, 0.79 m after 600 s
}
MANUAL_OVER_PRECISE = 20.0
"""The manual method's largest horizontal error from the same start is at least this many times
the precise one's (measured: 300, 670, 550)."""


def errors_from_truth(run_dir, method):
    """(horizontal m, up m, velocity m/s) arrays of a method from the truth start."""
    log = imu_log.read_log(run_dir / "imu.txt")
    truth = tables.read_csv(run_dir / "truth.csv")
    settings = tables.read_json(run_dir / "run.json")
    nav = navigate(
        log,
        StartPoint(**settings["start"]),
        NavigatorConfig(align_s=settings["align_s"], method=method, gravity="jsbsim", init="truth"),
        truth=truth,
        increments=settings["imu"]["increments"],
    )
    t_rows, n_rows = match_times(truth, nav.frame)
    assert len(t_rows) == len(nav.frame)
    col = lambda frame, names: frame[names].to_numpy()  # noqa: E731
    north, east, up = position_errors_m(
        *col(t_rows, ["lat_deg", "lon_deg", "alt_m"]).T,
        *col(n_rows, ["lat_deg", "lon_deg", "alt_m"]).T,
    )
    velocity = ["v_east_mps", "v_north_mps", "v_up_mps"]
    v_error = np.linalg.norm(col(n_rows, velocity) - col(t_rows, velocity), axis=1)
    return np.hypot(north, east), up, v_error


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=pytest.mark.xdist_group(n)) for n in BOUNDS]
)
def test_precise_from_truth_stays_near_the_truth(name):
    _, run_dir = flown(name)
    horizontal_m, vertical_m, velocity_mps = BOUNDS[name]
    horizontal, up, v_error = errors_from_truth(run_dir, "precise")
    assert horizontal[0] == 0.0 and up[0] == 0.0 and v_error[0] == 0.0
    assert horizontal.max() < horizontal_m
    assert np.abs(up).max() < vertical_m
    assert v_error.max() < velocity_mps
    manual_horizontal, _, _ = errors_from_truth(run_dir, "manual")
    assert manual_horizontal.max() > MANUAL_OVER_PRECISE * horizontal.max()


@pytest.mark.xdist_group("takeoff")
def test_init_truth_first_row_is_the_truth_row(tmp_path, capsys):
    _, run_dir = flown("takeoff")
    out = tmp_path / "out"
    assert (
        cli.main(
            [
                "navigate",
                str(run_dir),
                "--method",
                "precise",
                "--init",
                "truth",
                "--out",
                str(out),
                "--no-report",
            ]
        )
        == 0
    )
    assert "start from the truth at t = 210.00 s (alignment skipped)" in capsys.readouterr().out
    nav_lines = (out / "nav.csv").read_text().splitlines()
    truth_lines = (run_dir / "truth.csv").read_text().splitlines()
    n = len(NAV_COLUMNS)
    assert nav_lines[0].split(",") == list(NAV_COLUMNS)
    assert truth_lines[0].split(",")[:n] == list(NAV_COLUMNS)
    first = nav_lines[1].split(",")
    (row,) = [line.split(",")[:n] for line in truth_lines[1:] if line.startswith(first[0] + ",")]
    assert first == row  # the same digits, column by column
    summary = tables.read_json(out / "summary.json")
    navigation = summary["navigation"]
    assert navigation["init"] == "truth" and navigation["method"] == "precise"
    # what the report and compare say of such a result
    notes = page.overview_notes(tables.read_json(run_dir / "run.json"), navigation, summary)
    assert "start from the truth (alignment skipped)" in " ".join(
        line.strip() for line in notes[:3]
    )
    config = NavigatorConfig.from_settings(navigation, out / "summary.json")
    result = compare.Result(out / "nav.csv", None, None, None, {}, navigation, config)
    assert compare.labels_of([result]) == ["precise, gravity manual, from truth"]


def test_init_truth_without_truth_is_one_line(tmp_path, capsys):
    from synth import stationary

    log, _ = stationary(55.7, 150.0, 0.0, 0.0, 0.0, 200.0)
    path = tmp_path / "bare.txt"
    imu_log.write_log(path, log)
    argv = ["navigate", str(path), "--lat-deg", "55.7", "--lon-deg", "37.6", "--alt-m", "150"]
    assert cli.main([*argv, "--init", "truth"]) == 2
    err = capsys.readouterr().err
    assert err == f"ins_sim: {path}: --init truth needs the run's truth.csv beside the log\n"
    assert not (tmp_path / "nav.csv").exists()
