"""Study ``budget``: the error budget of one flight, how much of the navigation error is the
algorithm's, how much the alignment's and how much the sensors' (docs/studies/budget.md).

Four navigations of the run's log, each adding one source to the one before:

    manual, from truth      the manual's Euler step alone (no alignment, ideal sensors)
    precise, from truth     the floor: what is left with coning, sculling, mid-interval rates
    manual, aligned         plus the manual's alignment on the parked aircraft
    manual, aligned, PRESET plus the preset's sensor errors (sensors.presets, seed of run.json)

All with the gravity the log was made with (JSBSim's for a flight, eq. 2.1 for a synthetic
run) and the baro3 loop on the true height (nav.vertical): the free vertical channel grows as
cosh(t / 571 s) whatever the method, and over an hour its error would swamp the horizontal
budget this study is about.
"""

from dataclasses import replace

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ins_sim.exceptions import Parameter
from ins_sim.inputs import run as run_input
from ins_sim.nav.config import NavigatorConfig
from ins_sim.parameters import flag
from ins_sim.scoring import nav_errors
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping
from ins_sim.studies.common import StudyResult, flight_input, markdown_table, report_samples, thin

DEFAULT_PRESET = "tactical"
BUDGET_MIN = (1, 5, 10, 30, 60)
"""Navigation times (min) of the table, and the end of the flight."""
VERTICAL = "baro3"


def errors_of(truth, frame):
    """(t since start s, horizontal m, up m, |dV| m/s) of a navigation against the truth
    (scoring.nav_errors.errors)."""
    e = nav_errors.errors(truth, frame)
    return tuple(e[c].to_numpy() for c in ("nav_time_s", "horizontal_m", "up_m", "velocity_mps"))


def run(run_dir=None, preset=DEFAULT_PRESET):
    """The four lines of the budget of the flight in ``run_dir``, with the sensor errors of
    ``preset`` (a name of sensors.presets.PRESETS) on the last."""
    inp = flight_input(run_dir, "budget")
    sensor_errors = errors_from_mapping({"preset": preset}, Parameter("preset"))
    log, truth = run_input.read(inp)
    seed = inp.settings.get("seed") or 0
    gravity = "jsbsim" if inp.settings.get("aircraft") else "manual"
    base = NavigatorConfig(gravity=gravity, vertical=VERTICAL)
    heights = run_input.altimeter_heights(inp, log, truth, base)

    def navigated(log_used, method, init, lookahead=False):
        config = replace(base, method=method, init=init, lookahead=lookahead)
        nav = run_input.navigate_run(inp, log_used, truth, config, altimeter_m=heights)
        return errors_of(truth, nav.frame)

    corrupted = corrupt_log(log, sensor_errors, seed, where=inp.imu_path)
    lines = {
        "manual, from truth": navigated(log, "manual", "truth"),
        "precise, from truth": navigated(log, "precise", "truth"),
        "manual, aligned": navigated(log, "manual", "align"),
        f"manual, aligned, {preset}": navigated(corrupted, "manual", "align"),
    }
    lookahead_gain_m = (
        None  # exact increments: the precise method adds no slope term for the next sample to move
        if inp.increments == "exact"
        else float(
            np.abs(
                navigated(log, "precise", "truth", True)[1] - lines["precise, from truth"][1]
            ).max()
        )
    )
    rows = []
    for line, (t, horizontal, up, dv) in lines.items():
        marks = report_samples(t, BUDGET_MIN) + [("end", len(t) - 1)]
        for mark, k in marks:
            rows.append(
                {
                    "line": line,
                    "at": mark if mark == "end" else f"{mark} min",
                    "t_min": float(t[k] / 60.0),
                    "horizontal_m": float(horizontal[k]),
                    "up_m": float(up[k]),
                    "velocity_mps": float(dv[k]),
                }
            )
    table = pd.DataFrame(rows)
    name = inp.settings.get("scenario") or str(run_dir)
    return StudyResult(
        "budget",
        table,
        _figure(lines, name),
        _markdown(table, run_dir, preset, seed, gravity, inp.align_s, lookahead_gain_m),
    )


def _figure(lines, name):
    fig = Figure(figsize=(11, 7.5), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    for k, (line, (t, horizontal, _up, dv)) in enumerate(lines.items()):
        step = thin(len(t))
        top.semilogy(t[step] / 60, np.maximum(horizontal[step], 1e-6), lw=1.2, color=f"C{k}")
        bottom.semilogy(t[step] / 60, np.maximum(dv[step], 1e-9), lw=1.2, color=f"C{k}", label=line)
    top.set_ylabel("horizontal position error (m)")
    bottom.set_ylabel("velocity error |dV| (m/s)")
    bottom.set_xlabel("time since the end of the alignment interval (min)")
    for ax in (top, bottom):
        ax.grid(alpha=0.3, which="both")
    bottom.legend(fontsize=8)
    fig.suptitle(f"Error budget of {name}: algorithm, alignment, sensors (baro3 on true height)")
    return fig


def _lookahead_sentence(lookahead_gain_m):
    if lookahead_gain_m is None:
        return (
            "This flight's log holds exact increments, to which the precise method adds no "
            "coning or sculling term: the next sample has nothing to change here."
        )
    return (
        "This log's samples are taken as an integrating IMU's; the next sample changes the "
        f"precise line's horizontal error by {lookahead_gain_m:.2g} m at most."
    )


def _markdown(table, run_dir, preset, seed, gravity, align_s, lookahead_gain_m):
    end = table[table["at"] == "end"].set_index("line")
    wide = table.pivot(index="line", columns="at", values="horizontal_m")
    order = [c for c in (f"{m} min" for m in BUDGET_MIN) if c in wide.columns] + ["end"]
    wide = wide.loc[list(dict.fromkeys(table["line"])), order].reset_index()
    duration_min = float(end["t_min"].iloc[0])
    flags = {p: flag(p) for p in ("preset", "seed")}
    init, method = flag("init"), flag("method")
    corrupt = (
        f"python -m ins_sim corrupt {run_dir} {flags['preset']} {preset} {flags['seed']} {seed}"
    )
    return f"""# Study: the error budget of a flight

Rerun: `python -m ins_sim study budget {run_dir} {flags["preset"]} {preset}`
(`make studies` flies `scenarios/cruise-1h.yaml` first).

How much of a navigation error is the algorithm's, how much the alignment's and how much the
sensors'? The same log of `{run_dir}` ({duration_min:.1f} minutes after the alignment interval)
is navigated four times, each line adding one source of error to the one before it. All four
use the `{gravity}` gravity model (the one the log was made with) and the `baro3` loop on the
true height, so that the free vertical channel, unstable with the time constant 571 s whatever
the method (see [vertical](vertical.md)), does not swamp the horizontal budget over an hour.

1. **manual, from truth** (`navigate {init} truth`): the manual's method started from the true
   position, velocity and attitude at the end of the alignment interval, on the ideal log.
   What it shows is the error of its explicit Euler step alone: the specific force resolved
   with the attitude at the start of each interval (not over it), the Coriolis and gravity
   terms and the position taken at t_i.
2. **precise, from truth** (`navigate {method} precise {init} truth`): the floor. The same start
   and log with the rotation vector and its coning term, the rotation and sculling terms of
   the velocity, the Earth and transport rates over the interval and the trapezoid rule for
   position ([algorithms.md](../algorithms.md), "The navigator, method precise"). What is
   left is the log's own fidelity to the flight and the terms the corrections neglect. The
   project's logs hold exact increments (run.json imu.increments), which contain the coning
   and sculling terms already, so these are not added again ("The project's log and the
   coning term" there).
3. **manual, aligned** (`navigate`): the manual's method with its own alignment (section 3.2)
   on the first {align_s:g} seconds of the log. A parked JSBSim aircraft is not quite
   still: fuel burn unloads its gear and pitches it by about a microradian in three minutes,
   which the alignment reads as an Earth-rate error and turns into a heading error of a few
   thousandths of a degree; the heading error then grows a cross-track error with the
   distance flown.
4. **manual, aligned, {preset}**: the log with the `{preset}` preset's sensor errors put in
   (`{corrupt}` writes this log, to
   the file's decimals),
   aligned and navigated as in line 3. Turn-on biases, noise, scale factors and misalignments
   now enter both the alignment and the navigation.

![budget](budget.png)

Horizontal position error (m), navigation minus truth:

{markdown_table(wide, ".3g")}

What the next sample would buy: the precise method uses the sample before each interval only
(it could run in real time). Taking the coning and sculling slopes centrally, from the samples
on both sides, is exact for rates quadratic in time rather than linear, for an integrating
IMU's log; for classical coning and sculling both give the same correction
(tests/test_precise.py). {_lookahead_sentence(lookahead_gain_m)}

All lines, at the report times and at the end (velocity |dV| in m/s):

{markdown_table(table.drop(columns="at"))}
"""
