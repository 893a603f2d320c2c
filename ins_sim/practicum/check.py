"""What a student can check of a trajectory before handing it in, with the hand-out alone (no
truth): the file reads as the grader reads it (practicum.trajectory), its rows lie on the
log's sample times, its first row after the alignment is where the flight starts (not radians,
not metres East and North), its first row of navigation is the start point of start.txt, and
its rows cover the navigation interval as the criterion ``coverage`` asks.

What needs the flight (the errors against it and against the reference solutions) is left to
the grader.
"""

import numpy as np
import pandas as pd

from ins_sim.files import imu_log
from ins_sim.files.tables import NAV_COLUMNS, time_keys
from ins_sim.inputs import run as run_input
from ins_sim.nav.earth import position_errors_m
from ins_sim.nav.navigator import alignment_samples
from ins_sim.practicum import trajectory as student
from ins_sim.practicum.criteria import load_criteria
from ins_sim.practicum.grade import longest_gap

START_TOLERANCE_M = 0.01
"""The first row of navigation is the start point itself (the state before the first sample
is applied); one written with the file's decimals lies within a centimetre of it."""


def start_track(t_s, start):
    """The start point at the log's sample times ``t_s`` (tables.NAV_COLUMNS), standing for
    the flight in match's check of the first row: within trajectory.CHECK_START_WITHIN_S of
    the alignment's end an aircraft that stood still rolls and climbs far less than
    trajectory.FAR_M and FAR_HEIGHT_M."""
    frame = pd.DataFrame(0.0, index=range(len(t_s)), columns=list(NAV_COLUMNS))
    frame["t_s"] = t_s
    frame["lat_deg"], frame["lon_deg"], frame["alt_m"] = start.lat_deg, start.lon_deg, start.alt_m
    return frame


def check_handin(handout_dir, trajectory_path, criteria=None):
    """Check a trajectory against a hand-out folder (imu.txt, start.txt) or a run directory.

    Parameters
    ----------
    handout_dir : str or Path
        The hand-out (inputs.run.resolve reads its start.txt).
    trajectory_path : str or Path
        The student's file (practicum.trajectory).
    criteria : str, Path or None
        A criteria file for ``coverage`` (default: practicum.criteria.DEFAULT_PATH).

    Returns
    -------
    (bool, list of str)
        Ready to hand in, and the lines that say what was checked and found.

    Raises
    ------
    InputError
        The file cannot be read, a row is not on a sample time, or its first row looks like
        radians, metres or another flight: the one line the grader would give.
    """
    criteria = load_criteria(criteria)
    inp = run_input.resolve(handout_dir)
    log_t_s = imu_log.read_log(inp.imu_path, rate_hz=inp.rate_hz).t_s
    nav_start_s = float(log_t_s[alignment_samples(inp.align_s, inp.rate_hz)])
    nav_end_s = float(log_t_s[-1])
    trajectory = student.read_trajectory(trajectory_path)
    near = log_t_s <= nav_start_s + student.CHECK_START_WITHIN_S
    rows, left_out = student.match(
        trajectory, log_t_s, nav_start_s, start_track(log_t_s[near], inp.start), inp.start
    )
    t_s = rows["t_s"].to_numpy()
    left = (
        f"; {left_out} rows within the alignment left out, as the grader does" if left_out else ""
    )
    lines = [
        f"checked {trajectory.path}: {len(trajectory.frame)} rows of {trajectory.columns} "
        f"columns, t = {t_s[0]:.2f} to {t_s[-1]:.2f} s, every row at a sample time of "
        f"{inp.imu_path}{left}"
    ]
    problems = []
    first = rows.iloc[0]
    if time_keys([first["t_s"]])[0] == time_keys([nav_start_s])[0]:
        north, east, up = position_errors_m(
            inp.start.lat_deg,
            inp.start.lon_deg,
            inp.start.alt_m,
            first["lat_deg"],
            first["lon_deg"],
            first["alt_m"],
        )
        off_m = float(np.sqrt(north**2 + east**2 + up**2))
        lines.append(
            f"first row of navigation (t = {nav_start_s:.2f} s): {off_m:.3f} m from the start "
            "point of start.txt"
        )
        if off_m > START_TOLERANCE_M:
            problems.append(
                f"the first row of navigation is {off_m:.3f} m from the start point: it should "
                f"be the start point itself (within {START_TOLERANCE_M:g} m)"
            )
    else:
        lines.append(
            f"first row at t = {first['t_s']:.2f} s, after the start of navigation at "
            f"t = {nav_start_s:.2f} s"
        )
    coverage = next(c for c in criteria.items if c.name == "coverage")
    gap_s, gap_from_s, gap_to_s = longest_gap(t_s, nav_start_s, nav_end_s)
    judged = coverage.judge(gap_s, 0.0)
    lines.append(
        f"coverage: the longest stretch of t = {nav_start_s:.2f} to {nav_end_s:.2f} s without a "
        f"row is {gap_s:.2f} s, from t = {gap_from_s:.2f} to {gap_to_s:.2f} s (at most "
        f"{judged['bound']:g} s, criteria {criteria.source}): "
        f"{'pass' if judged['pass'] else 'FAIL'}"
    )
    if not judged["pass"]:
        problems.append(
            f"no row from t = {gap_from_s:.2f} to {gap_to_s:.2f} s ({gap_s:.2f} s; the criterion "
            f"coverage allows {judged['bound']:g} s)"
        )
    if problems:
        lines += [f"NOT READY: {p}" for p in problems]
    else:
        lines.append(
            "ready to hand in: the grader reads this file, its times and its coverage (the "
            "errors against the flight are for the grader to find)"
        )
    return not problems, lines
