"""Study ``outage``: how far the aided navigator drifts through 60 s GNSS outages, beside the
sigma its filter reports at each outage's end (docs/studies/outage.md).

The protocol of KF-GINS's evaluation (GPS Solutions 29:202, 2025): outages of OUTAGE_S every
PERIOD_S, in three phasings (outages starting at PHASES_S into each period), the first period
starting CONVERGE_S after the end of the alignment interval so that the filter has converged
on GNSS first. For each phasing the GNSS fixes are simulated in memory (flight.gnss.simulate)
from one seed with that phasing's outages, so the three phasings see the same receiver errors
and differ only in the fixes left out. The log is a corrupted one (imu-NAME.txt) and the
filter is matched to it (run.json's sensor_errors for that log, inputs.aiding.imu_model_of).

Per outage, over the samples from its start to the last covariance grid point before the first
fix after it: the largest horizontal position error sqrt(dN^2 + dE^2), vertical |dU|,
horizontal velocity sqrt(dVE^2 + dVN^2) and heading |dpsi| ("drift": navigation minus truth,
scoring.nav_errors), and the filter's sigma of the same quantity at that grid point
(sqrt(sigma_N^2 + sigma_E^2) for the horizontal ones). Per phasing and overall: the RMS over
outages of the largest drift and of the end sigma, and their ratio. For a matched filter the
RMS of the error at the outage's end is the end sigma (for the horizontal ones E|e|^2 =
sigma_N^2 + sigma_E^2); the largest over an outage whose error grows is about the end's, so
the ratio is near 1 (a little above where the error also wanders before the end).
"""

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import imu_log, runs
from ins_sim.flight.gnss import simulate
from ins_sim.inputs import aiding
from ins_sim.inputs import run as run_input
from ins_sim.nav.aided import FilterSettings, GnssNoise, navigate_aided
from ins_sim.nav.config import Method, NavigatorConfig
from ins_sim.parameters import flag
from ins_sim.scoring import nav_errors
from ins_sim.sensors.error_model import COUPLING
from ins_sim.sensors.gnss import GnssSettings
from ins_sim.studies.common import StudyResult, markdown_table

OUTAGE_S = 60.0
PERIOD_S = 180.0
PHASES_S = (0.0, 60.0, 120.0)
CONVERGE_S = 300.0
"""GNSS-aided time after the alignment interval before the first period (s)."""
QUANTITIES = (
    # (name, error columns, unit)
    ("horizontal", ("north_m", "east_m"), "m"),
    ("vertical", ("up_m",), "m"),
    ("velocity", ("v_east_mps", "v_north_mps"), "mps"),
    ("heading", ("psi_arcmin",), "arcmin"),
)
"""The drifts of the table: the length of these error columns, their sigma the length of the
``sigma_`` columns of the same names (filter.csv)."""


def outage_windows(duration_s, align_s, phase_s):
    """[(start_s, duration_s)] of one phasing's outages, times from the log's first sample:
    starting at align_s + CONVERGE_S + phase_s and every PERIOD_S after, each ending before
    the log's ``duration_s``."""
    first = align_s + CONVERGE_S + phase_s
    count = int(np.floor((duration_s - first - OUTAGE_S) / PERIOD_S + 1e-9)) + 1
    return tuple((first + k * PERIOD_S, OUTAGE_S) for k in range(max(count, 0)))


def drift_rows(errors, sigma, fix_t_s, windows, t0_s):
    """One row per outage window (start_s, duration_s from t0_s): its times, and for each of
    QUANTITIES the largest error over the outage (``errors``: scoring.nav_errors.errors) and
    the sigma (``sigma``: nav.aided SIGMA_COLUMNS) at the last grid point before the first
    fix (validity times ``fix_t_s``) after it."""
    t_err = errors["t_s"].to_numpy()
    t_sig = sigma["t_s"].to_numpy()
    rows = []
    for start_s, _duration_s in windows:
        begin = t0_s + start_s
        after = fix_t_s[fix_t_s > begin + 1e-9]
        end = after[0] if len(after) else np.inf
        k = int(np.searchsorted(t_sig, end - 1e-6)) - 1
        t_end = float(t_sig[k])
        inside = (t_err >= begin - 1e-6) & (t_err <= t_end + 1e-6)
        row = {"start_s": start_s, "sigma_at_s": t_end - t0_s}
        for name, columns, unit in QUANTITIES:
            e = np.sqrt(sum(errors[c].to_numpy()[inside] ** 2 for c in columns))
            s = np.sqrt(sum(sigma["sigma_" + c].to_numpy()[k] ** 2 for c in columns))
            row[f"drift_{name}_{unit}"] = float(e.max())
            row[f"sigma_{name}_{unit}"] = float(s)
        rows.append(row)
    return rows


def summary(per_outage):
    """Per phasing and overall: the outages' count, and for each of QUANTITIES the RMS of the
    largest drift, the RMS of the end sigma and their ratio."""
    groups = [(f"{p:g} s", per_outage[per_outage["phase_s"] == p]) for p in PHASES_S]
    rows = []
    for label, part in [*groups, ("all", per_outage)]:
        row = {"phasing": label, "outages": len(part)}
        for name, _columns, unit in QUANTITIES:
            drift = float(np.sqrt(np.mean(part[f"drift_{name}_{unit}"] ** 2)))
            sigma = float(np.sqrt(np.mean(part[f"sigma_{name}_{unit}"] ** 2)))
            row[f"rms_drift_{name}_{unit}"] = drift
            row[f"rms_sigma_{name}_{unit}"] = sigma
            row[f"ratio_{name}"] = drift / sigma
        rows.append(row)
    return pd.DataFrame(rows)


def fly_outages(
    log, ideal, truth, start, config, errors, receiver, seed, rate_hz, increments, where="IMU log"
):
    """(per-outage DataFrame with ``phase_s``, {phase_s: (AidedNavigation, errors, fixes)}) of
    the three phasings: GNSS of ``receiver`` (sensors.gnss.GnssSettings, its outages replaced
    by the phasing's) simulated from ``seed`` on the ideal log, the corrupted ``log``
    navigated by the filter with the SensorErrors ``errors``."""
    t_s = np.asarray(log.t_s, dtype=float)
    t0_s, duration_s = float(t_s[0]), float(t_s[-1] - t_s[0])
    noise = GnssNoise(
        sigma_h_m=receiver.sigma_m[0],
        sigma_v_m=receiver.sigma_m[1],
        vel_sigma_mps=receiver.vel_sigma_mps,
        lever_arm_m=receiver.lever_arm_m,
        latency_s=receiver.latency_s,
    )
    settings = FilterSettings(errors=errors, gnss=noise)
    rows, flown = [], {}
    for phase_s in PHASES_S:
        windows = outage_windows(duration_s, config.align_s, phase_s)
        if not windows:
            raise InputError(
                where,
                f"the log holds {duration_s:.0f} s: too short for one {OUTAGE_S:g} s outage "
                f"after {config.align_s:g} s of alignment and {CONVERGE_S:g} s with GNSS",
            )
        phased = GnssSettings(**{**vars(receiver), "outages": windows})
        fixes = simulate(truth, ideal, phased, seed)
        result = navigate_aided(
            log, start, config, fixes, settings, rate_hz=rate_hz, truth=truth, increments=increments
        )
        err = nav_errors.errors(truth, result.navigation.frame)
        fix_t = fixes["t_s"].to_numpy(dtype=float) - receiver.latency_s
        for row in drift_rows(err, result.sigma, fix_t, windows, t0_s):
            rows.append({"phase_s": phase_s, **row})
        flown[phase_s] = (result, err, fixes)
    return pd.DataFrame(rows), flown


def _default_imu(inp):
    """The run's one corrupted log (run.json's sensor_errors), else InputError asking for it."""
    entries = inp.settings.get("sensor_errors") or {}
    logs = sorted(e["imu"] for e in entries.values() if isinstance(e, dict) and "imu" in e)
    if len(logs) != 1:
        found = f"it records {', '.join(logs)}" if logs else "it records none"
        raise InputError(
            Parameter("imu"),
            f"the outage study needs a corrupted log of the run (make one with the corrupt "
            f"command) named with {flag('imu')}; {found}",
        )
    return logs[0]


def _receiver(inp, gnss):
    """(GnssSettings, seed) of the receiver: run.json's gnss.NAME for ``gnss`` (its settings
    and seed), else the defaults of sensors.gnss with the run's seed."""
    seed = inp.settings.get("seed") or 0
    if gnss is None:
        return GnssSettings(), seed
    receiver, recorded_seed = aiding.recorded_receiver(inp, gnss, "gnss")
    return receiver, seed if recorded_seed is None else recorded_seed


def run(run_dir=None, imu=None, gnss=None):
    """The outage study of the run ``run_dir``: its corrupted log ``imu`` (file name; default
    the run's only one) navigated with the matched filter and GNSS of run.json's gnss.``gnss``
    settings (default: sensors.gnss's defaults), in the three phasings."""
    if run_dir is None:
        raise InputError("study outage", "give a run directory with truth.csv, e.g. runs/cruise-1h")
    first = run_input.resolve(run_dir)
    inp = run_input.resolve(run_dir, imu=imu or _default_imu(first))
    if inp.truth_path is None or inp.run_dir is None:
        raise InputError(run_dir, f"the outage study needs a run directory with {runs.TRUTH_NAME}")
    errors, model_source = aiding.imu_model_of(inp)
    receiver, seed = _receiver(inp, gnss)
    log, truth = run_input.read(inp)
    ideal = imu_log.read_log(inp.run_dir / runs.IMU_NAME, rate_hz=inp.rate_hz)
    gravity = "jsbsim" if inp.settings.get("aircraft") else "manual"
    config = NavigatorConfig(gravity=gravity, method=Method.PRECISE, align_s=inp.align_s)
    per_outage = fly_outages(
        log,
        ideal,
        truth,
        inp.start,
        config,
        errors,
        receiver,
        seed,
        inp.rate_hz,
        inp.increments,
        inp.imu_path,
    )[0]
    table = summary(per_outage)
    name = inp.settings.get("scenario") or str(run_dir)
    return StudyResult(
        "outage",
        table,
        _figure(per_outage, name),
        _markdown(table, run_dir, inp, errors, model_source, receiver, seed, gnss),
    )


def _figure(per_outage, name):
    fig = Figure(figsize=(11, 4.8), layout="constrained")
    axes = fig.subplots(1, 2)
    shown = (
        ("horizontal", "m", "horizontal position (m)"),
        ("heading", "arcmin", "heading (arcmin)"),
    )
    for ax, (quantity, unit, label) in zip(axes, shown):
        for k, phase_s in enumerate(PHASES_S):
            part = per_outage[per_outage["phase_s"] == phase_s]
            ax.loglog(
                part[f"sigma_{quantity}_{unit}"],
                part[f"drift_{quantity}_{unit}"],
                "o",
                ms=4,
                color=f"C{k}",
                label=f"outages at {phase_s:g} s of each period",
            )
        low = per_outage[[f"sigma_{quantity}_{unit}", f"drift_{quantity}_{unit}"]].min().min()
        high = per_outage[[f"sigma_{quantity}_{unit}", f"drift_{quantity}_{unit}"]].max().max()
        ax.loglog([low, high], [low, high], "k--", lw=1, label="drift = sigma")
        ax.set_xlabel(f"filter's sigma at the outage's end, {label}")
        ax.set_ylabel(f"largest drift in the outage, {label}")
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{name}: {OUTAGE_S:g} s GNSS outages every {PERIOD_S:g} s, drift vs sigma")
    return fig


def _markdown(table, run_dir, inp, errors, model_source, receiver, seed, gnss):
    rerun = f"python -m ins_sim study outage {run_dir} {flag('imu')} {inp.imu_path.name}"
    if gnss is not None:
        rerun += f" {flag('gnss')} {gnss}"
    n_all = int(table["outages"].iloc[-1])
    phases = ", ".join(f"{p:g}" for p in PHASES_S)
    source = f"run.json gnss.{gnss}" if gnss else "the receiver defaults of the gnss command"
    calibrated = any(np.any(np.asarray(getattr(errors, key))) for key in COUPLING)
    model = (
        "its scale factors and misalignments are among the filter's states, each a random "
        "constant whose sigma is the setting's magnitude"
        if calibrated
        else "it has no scale factors or misalignments"
    )
    return f"""# Study: drift through GNSS outages

Rerun: `{rerun}`
(`make studies` flies `scenarios/cruise-1h.yaml` and corrupts its log first, see the Makefile).

How far does the aided navigator ([filter.md](../filter.md)) drift when the GNSS goes away
for a minute, and does its filter know? The protocol is KF-GINS's: {OUTAGE_S:g} s outages
every {PERIOD_S:g} s, in three phasings (outages starting at {phases} s into each
period), the first period starting {CONVERGE_S:g} s after the {inp.align_s:g} s alignment
interval, so that the filter has converged on GNSS first; each outage ends before the log does.

- Log: `{inp.imu_path.name}` of `{run_dir}`, navigated by the filter matched to it
  ({model_source}; {model}) from the fine alignment.
- GNSS: simulated in memory for each phasing ({source}:
  {receiver.rate_hz:g} Hz, white {receiver.sigma_m[0]:g} m horizontal and {receiver.sigma_m[1]:g} m
  vertical, {receiver.vel_sigma_mps:g} m/s), seed {seed}, the same for the three phasings:
  they see the same receiver errors and differ only in the fixes left out.
- Drift: navigation minus truth over each outage, from its start to the last covariance grid
  point before the first fix after it; the largest horizontal position error
  sqrt(dN^2 + dE^2), vertical |dU|, horizontal velocity sqrt(dVE^2 + dVN^2) and heading |dpsi|.
- Sigma: the filter's at that grid point, sqrt(sigma_N^2 + sigma_E^2) for the horizontal ones.

For a matched filter the RMS over outages of the error at an outage's end is the sigma there
(E|e|^2 = sigma_N^2 + sigma_E^2 horizontally); the largest drift of an outage whose error
grows is about its end's, so the ratio RMS drift / RMS sigma should be near 1, a little above
it where the error wanders before the end. With n outages of a d-dimensional error the ratio's
sampling spread is about 1/sqrt(2 n d) (a chi-square of n d degrees of freedom), widened by
the errors' correlation from one outage to the next (the heading error lives for the whole
flight): {n_all} outages in all here.

![outage](outage.png)

RMS over outages of each outage's largest drift, the RMS of the filter's sigma at the outages'
ends, and their ratio (units in the names: m, m/s, arcmin):

{markdown_table(table, ".3g")}

{_findings(table)}

Context, not a comparison: KF-GINS's paper (GPS Solutions 29:202, 2025, Table 2)
quotes for this protocol on three open-sky car runs with a navigation-grade IMU (Leador-A15:
0.003 deg/sqrt(h), 0.027 deg/h) RMS largest drifts of 0.647 m horizontal, 0.587 m in height
and 0.020 deg heading for KF-GINS, 0.717 m, 0.455 m and 0.012 deg for Inertial Explorer.
A car, with its non-holonomic motion and that IMU, drifts far less than an aircraft with a
tactical one; what this study adds is the filter's own sigma beside the drift.

The outages one by one are in the figure; the per-phasing table is `outage.csv`.
"""


def _findings(table):
    """A sentence on the overall ratios of ``table`` (summary)."""
    overall = table.iloc[-1]
    ratios = ", ".join(
        f"{name} {overall[f'ratio_{name}']:.2f}" for name, _columns, _unit in QUANTITIES
    )
    spread = 1.0 / np.sqrt(2.0 * 2.0 * overall["outages"])
    return (
        f"Over all {int(overall['outages'])} outages the ratios are {ratios}; the sampling "
        f"spread alone of a two-dimensional error over these outages is {100.0 * spread:.0f} %. "
        "A filter told a better IMU than the log's is far outside: in tests/test_study_outage.py "
        "one told every bias and noise a hundred times smaller than the log's shows ratios of 19 "
        "to 50."
    )
