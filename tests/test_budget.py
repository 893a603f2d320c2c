"""Study ``budget`` (ins_sim/studies/budget.py): each line of the table is the navigation it
names, computed again here another way (the navigator's kernels called directly on the log
files that ``fly`` wrote for the take-off, the errors taken here), and the lines obey what
their sources make of them in closed form: the manual's Euler step lags the motion by half a
step, the precise method's floor lies far below it, a tactical IMU's errors swamp both. Bad
requests are one-line errors."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from flights import flown
from units import CM, M

from ins_sim import cli
from ins_sim.constants import BARO_LOOP_TIME_S, WGS84_A_M, WGS84_E2
from ins_sim.files import imu_log, tables
from ins_sim.nav.alignment import align
from ins_sim.nav.attitude import attitude_matrix
from ins_sim.nav.config import Gravity
from ins_sim.nav.navigator import run_kernel
from ins_sim.nav.precise import run_precise_kernel
from ins_sim.nav.vertical import loop_gains

TAKEOFF = pytest.mark.xdist_group("takeoff")
SAME_REL = 1e-5
"""budget.csv holds 6 significant digits."""
SAME_UP_M = 1e-6 * M
"""... and the vertical errors of the precise line are micrometres to a tenth of a mm."""
SENSOR_REL = 1e-4
"""imu-tactical.txt is the corrupted log rounded to the file's decimals (5e-13 deg/s,
5e-10 m/s^2), which moves the errors by far less than this."""
PRECISE_FLOOR_M = 1 * CM
"""The precise method from the truth on the flight's exact increments: what is left is the log's
fidelity to the flight and the terms its corrections neglect, millimetres over the take-off's
six minutes (docs/studies/budget.md: 5 mm)."""
PRECISE_BELOW = 30.0
"""The precise line lies at least this many times below the manual one: the manual's half-step
lag alone is 0.5 m after a minute (euler_lag), the precise floor 5 mm."""
TACTICAL_LEAST_M = 100 * M
"""A tactical IMU's turn-on gyro bias (sigma 1 deg/h per axis) about the horizontal East axis
aligns the heading wrong by d/(u cos(phi)) (manual 4.3, alignment 2), 0.12 rad per deg/h at
56 deg North; over the 3.75 km rolled in the first minute that is 450 m per deg/h. The
take-off's seed draws 225 m at one minute; the other lines are metres at most."""
DT_S = 0.01
"""The log's sample interval (100 Hz)."""


def time_keys(t_s):
    """Sample times in integer units of 0.1 ms, to match a log's samples with truth rows."""
    return np.round(np.asarray(t_s) * 1e4).astype(np.int64)


def read_run(run_dir, log_name="imu.txt"):
    """(run.json, the log, the truth rows at the navigation's samples, index of the first)."""
    settings = json.loads((run_dir / "run.json").read_text())
    log = imu_log.read_log(run_dir / log_name)
    truth = tables.read_csv(run_dir / "truth.csv")
    truth.index = time_keys(truth["t_s"])
    n0 = round(settings["align_s"] * settings["imu"]["rate_hz"])
    return settings, log, truth.loc[time_keys(log.t_s[n0:])].reset_index(drop=True), n0


def ellipsoid_errors(lat_rad, lon_rad, alt_m, truth):
    """(horizontal, up) in m of positions (rad, rad, m) from the truth rows, to first order in
    the difference: dphi (R_N + h), dlambda (R_E + h) cos(phi) with the radii of eq. 3.7 at the
    true latitude (the second order is 1e-6 of the error at 2 km)."""
    phi = np.radians(truth["lat_deg"].to_numpy())
    w = np.sqrt(1.0 - WGS84_E2 * np.sin(phi) ** 2)
    h = truth["alt_m"].to_numpy()
    north = (lat_rad - phi) * (WGS84_A_M * (1.0 - WGS84_E2) / w**3 + h)
    east = (lon_rad - np.radians(truth["lon_deg"].to_numpy())) * (WGS84_A_M / w + h) * np.cos(phi)
    return np.hypot(north, east), alt_m - h


def navigated_here(run_dir, log_name, method, init):
    """{column: (n,) errors} of the run's log ``log_name`` navigated by the kernel of
    ``method`` itself, from the truth row at the end of the alignment (``init`` "truth") or
    from the manual's alignment (eqs. 3.1-3.3) of the first align_s seconds at run.json's
    start, with JSBSim's gravity and the baro3 loop on the true height, as budget.md says;
    and nav_time_s."""
    settings, log, at, n0 = read_run(run_dir, log_name)
    omega_radps = np.radians(log.omega_dps)
    if init == "truth":
        first = at.iloc[0]
        L0 = attitude_matrix(*np.radians(first[["psi_deg", "theta_deg", "gamma_deg"]].tolist()))
        v0 = first[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy(dtype=float)
        start = first
    else:
        start = settings["start"]
        L0 = align(omega_radps[:n0], log.f_mps2[:n0], math.radians(start["lat_deg"])).L
        v0 = np.zeros(3)
    args = (
        omega_radps[n0:],
        log.f_mps2[n0:],
        np.append(np.diff(log.t_s[n0:]), DT_S),
        L0,
        math.radians(start["lat_deg"]),
        math.radians(start["lon_deg"]),
        float(start["alt_m"]),
        int(Gravity.JSBSIM),
        at["alt_m"].to_numpy(),
        loop_gains("baro3", BARO_LOOP_TIME_S),
        v0,
    )
    if method == "precise":
        before = (omega_radps[n0 - 1], log.f_mps2[n0 - 1], log.t_s[n0] - log.t_s[n0 - 1])
        state = run_precise_kernel(*args, before=before, increments=settings["imu"]["increments"])
    else:
        state = run_kernel(*args)
    horizontal, up = ellipsoid_errors(state[:, 0], state[:, 1], state[:, 2], at)
    dv = state[:, 3:6] - at[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy()
    return {
        "nav_time_s": log.t_s[n0:] - log.t_s[n0],
        "horizontal_m": horizontal,
        "up_m": up,
        "velocity_mps": np.linalg.norm(dv, axis=1),
    }


def euler_lag(run_dir):
    """What the manual's explicit Euler step (eqs. 3.14-3.15, every term at t_i) makes of a
    motion, in closed form from the log and the truth alone, at each navigation sample:

    * the position moved with the velocity at t_i lags the truth by dt/2 (V(t) - V(0)) (exact
      for a velocity linear over each step): half_step_m, horizontally;
    * the specific force resolved with the attitude at t_i instead of over the interval is off
      by dt/2 omega x f in each step: a velocity error of at most velocity_bound_mps =
      sum dt^2/2 |omega_i x f_i|, and a position error of at most its integral,
      position_bound_m."""
    _, log, at, n0 = read_run(run_dir)
    v = at[["v_east_mps", "v_north_mps"]].to_numpy()
    omega_x_f = np.cross(np.radians(log.omega_dps[n0:]), log.f_mps2[n0:])
    per_step = 0.5 * DT_S**2 * np.linalg.norm(omega_x_f, axis=1)
    velocity_bound = np.concatenate([[0.0], np.cumsum(per_step)[:-1]])
    return {
        "half_step_m": 0.5 * DT_S * np.linalg.norm(v - v[0], axis=1),
        "velocity_bound_mps": velocity_bound,
        "position_bound_m": np.cumsum(velocity_bound) * DT_S,
    }


LINES = {
    "manual, from truth": ("imu.txt", "manual", "truth"),
    "precise, from truth": ("imu.txt", "precise", "truth"),
    "manual, aligned": ("imu.txt", "manual", "align"),
    "manual, aligned, tactical": ("imu-tactical.txt", "manual", "align"),
}
"""Each line of the budget and what it names: the log, the method, the start."""


@TAKEOFF
def test_budget_lines_are_the_navigations_they_name(tmp_path, capsys):
    _, run_dir = flown("takeoff")
    assert cli.main(["study", "budget", str(run_dir), "--out", str(tmp_path)]) == 0
    assert "manual, aligned, tactical" in capsys.readouterr().out
    table = pd.read_csv(tmp_path / "budget.csv")
    assert "![budget](budget.png)" in (tmp_path / "budget.md").read_text()
    assert (tmp_path / "budget.png").stat().st_size > 10_000
    assert list(dict.fromkeys(table["line"])) == list(LINES)
    assert list(table.loc[table["line"] == "precise, from truth", "at"]) == [
        "1 min",
        "5 min",
        "end",
    ]

    lag = euler_lag(run_dir)
    lines = {}
    for line, (log_name, method, init) in LINES.items():
        here = navigated_here(run_dir, log_name, method, init)
        rows = table[table["line"] == line]
        rel = SENSOR_REL if "tactical" in line else SAME_REL
        for _, row in rows.iterrows():
            k = round(row["t_min"] * 60.0 / DT_S)
            assert here["nav_time_s"][k] == pytest.approx(row["t_min"] * 60.0, abs=0.1 * DT_S)
            for column in ("horizontal_m", "velocity_mps"):
                assert row[column] == pytest.approx(here[column][k], rel=rel), (line, row["at"])
            assert row["up_m"] == pytest.approx(here["up_m"][k], rel=rel, abs=SAME_UP_M), line
        lines[line] = rows.set_index("at")

    manual, precise = lines["manual, from truth"], lines["precise, from truth"]
    for at, row in manual.iterrows():
        k = round(row["t_min"] * 60.0 / DT_S)
        # the Euler step's own error: the half-step lag, give or take the attitude lag's
        assert abs(row["horizontal_m"] - lag["half_step_m"][k]) <= lag["position_bound_m"][k], at
        assert row["velocity_mps"] <= lag["velocity_bound_mps"][k], at
        # the precise method integrates over the interval: neither lag, millimetres left
        assert precise.loc[at, "horizontal_m"] < PRECISE_FLOOR_M, at
        assert precise.loc[at, "horizontal_m"] < manual.loc[at, "horizontal_m"] / PRECISE_BELOW, at
        assert lines["manual, aligned, tactical"].loc[at, "horizontal_m"] > TACTICAL_LEAST_M, at
    end = {line: rows.loc["end", "horizontal_m"] for line, rows in lines.items()}
    assert (
        end["precise, from truth"]
        < end["manual, from truth"]
        < end["manual, aligned"]
        < end["manual, aligned, tactical"]
    )


@pytest.mark.parametrize(
    "argv, message",
    [
        (["study", "budget"], "ins_sim: study budget: give a run directory with truth.csv"),
        (["study", "alignment", "--preset", "tactical"], "ins_sim: --preset: study alignment"),
    ],
)
def test_bad_budget_requests_are_one_line(argv, message, capsys, tmp_path):
    assert cli.main([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(message) and err.count("\n") == 1
    assert not list(tmp_path.iterdir())


@TAKEOFF
def test_unknown_preset_is_one_line(capsys, tmp_path):
    _, run_dir = flown("takeoff")
    assert (
        cli.main(["study", "budget", str(run_dir), "--preset", "bogus", "--out", str(tmp_path)])
        == 2
    )
    err = capsys.readouterr().err
    assert err.startswith("ins_sim: --preset: ") and "bogus" in err and err.count("\n") == 1
