"""``allan RUN --imu NAME``: the Allan deviation of the six channels of a corrupted log, the
curves its sensor-error settings predict, and the fitted terms against the settings
(analysis.allan_log), written into ``allan-NAME/`` whole (allan.csv, allan.json, allan.png,
allan.html)."""

from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.analysis.allan_fit import DETECTION_SE
from ins_sim.analysis.allan_log import (
    CHANNELS,
    MIN_STATIONARY_S,
    NOT_DETECTED,
    TERM_NAMES,
    UNITS,
    fit_log,
    term_unit,
)
from ins_sim.app.outcome import Outcome, kept_lines, wrote_line
from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import checks, imu_log, outputs, runs, tables
from ins_sim.inputs import run as run_input
from ins_sim.report import allan_page, plots
from ins_sim.report.text import text_table
from ins_sim.sensors.error_model import recorded_errors

CSV_DECIMALS = 12
"""Digits after the point of allan.csv's deviations: accelerometers' reach 1e-6 m/s^2."""
FILES = ("allan.csv", "allan.json", "allan.png", "allan.html")
KIND = "ins_sim allan"


def allan(run_dir, imu, out=None, force=False):
    """The Allan deviation of imu-NAME.txt of a run against its settings.

    Parameters
    ----------
    run_dir : str or Path
        A run directory holding imu.txt, run.json and the corrupted log.
    imu : str
        NAME of imu-NAME.txt (or that file's name), recorded in run.json's sensor_errors.
    out : str, Path or None
        The folder to write (default RUN/allan-NAME), by the rule of output folders
        (files.outputs: what else it holds is kept).
    force : bool
        Replace files of someone else's where the outputs go.

    Returns
    -------
    (table, written): the fit table (DataFrame, one row per channel) and the paths written.
    """
    run_dir = Path(run_dir)
    file_name = imu if imu.endswith(".txt") else runs.corrupted_name(imu)
    name = file_name.removeprefix("imu-").removesuffix(".txt")
    checks.check_name(name, Parameter("imu"), "log name")
    inp = run_input.resolve(run_dir, imu=file_name)
    ideal = imu_log.read_log(run_dir / runs.IMU_NAME, rate_hz=inp.rate_hz)
    corrupted = imu_log.read_log(inp.imu_path, rate_hz=inp.rate_hz)
    if len(ideal) != len(corrupted) or not np.array_equal(ideal.t_s, corrupted.t_s):
        raise InputError(inp.imu_path, f"does not have the sample times of {runs.IMU_NAME}")
    settings_path = run_dir / runs.SETTINGS_NAME
    found = recorded_errors(inp.settings, file_name, settings_path)
    if found is None:
        raise InputError(settings_path, f"no sensor_errors entry records {file_name}")
    errors = found[1]
    dt_s = 1.0 / inp.rate_hz
    fit = fit_log(ideal, corrupted, errors, inp.rate_hz)
    if fit.samples * dt_s < MIN_STATIONARY_S:
        raise InputError(
            inp.imu_path,
            f"the aircraft is at rest for {fit.samples * dt_s:g} s only; the Allan deviation "
            f"needs {MIN_STATIONARY_S:g} s (a stationary run: python -m ins_sim stationary)",
        )
    table = pd.DataFrame(fit.rows)
    csv = {"tau_s": fit.curve.tau_s, "half_width": fit.curve.half_width}
    for k, channel in enumerate(CHANNELS):
        key = channel.replace(" ", "_")
        csv[f"{key}_adev"] = fit.curve.adev[:, k]
        csv[f"{key}_model"] = fit.models[channel]
    title = f"{inp.settings.get('scenario') or 'run'}: Allan deviation of {file_name}"
    png = plots.png_bytes(allan_page.figure(fit.curve, fit.models, fit.presets, title))
    document = {
        "kind": KIND,
        "run": str(run_dir),
        "imu": file_name,
        "stationary_s": fit.samples * dt_s,
        "units": UNITS,
        "not_detected": f"null: the fitted term lies within {DETECTION_SE:g} standard errors "
        "of zero",
        "fits": fit.rows,
    }
    out_dir = Path(out) if out is not None else run_dir / f"allan-{name}"
    files = {
        "allan.csv": tables.format_csv(
            pd.DataFrame(csv), {key: CSV_DECIMALS for key in csv if key != "tau_s"} | {"tau_s": 4}
        ),
        "allan.json": tables.json_bytes(document),
        "allan.png": png,
        "allan.html": allan_page.html_page(fit, title, png, runs.IMU_NAME, dt_s).encode("utf-8"),
    }
    inputs = [run_dir / runs.IMU_NAME, inp.imu_path, settings_path]
    with outputs.folder(
        out_dir, "allan", force=force, inputs=inputs, earlier=_is_allan_dir, planned=FILES
    ) as (tmp, written):
        for file_name_out in FILES:
            (tmp / file_name_out).write_bytes(files[file_name_out])
    return table, tuple(out_dir / f for f in FILES), written.kept


def _is_allan_dir(path):
    """An earlier allan output from before manifests (allan.json of KIND; files.outputs)."""
    path = Path(path)
    try:
        return tables.read_json(path / "allan.json").get("kind") == KIND
    except (InputError, OSError):
        return False


def run(run_dir=None, *, imu, out=None, force=False):
    """The ``allan`` command: allan() of the run (default: the newest) and its fit table."""
    run_dir = runs.latest_run() if run_dir is None else run_dir
    table, written, kept = allan(run_dir, imu, out=out, force=force)
    folder = written[0].parent
    return Outcome([*fit_lines(table), wrote_line(written), *kept_lines(folder, kept)], written)


def fit_lines(table):
    """The printed table of the fitted terms against the settings, a line per channel and
    term with its unit; a term the data do not support is NOT_DETECTED."""

    def shown(value, missing):
        return missing if value is None or value != value else f"{value:.4g}"

    rows = [
        [
            row["channel"],
            term,
            term_unit(row["channel"], term),
            shown(row[f"{term}_fitted"], NOT_DETECTED),
            shown(row[f"{term}_settings"], "none"),
        ]
        for row in table.to_dict("records")
        for term in TERM_NAMES
    ]
    header = ["channel", "term", "unit", "fitted", "settings"]
    note = (
        f"{NOT_DETECTED}: the fitted term lies within {DETECTION_SE:g} standard errors of zero "
        "(docs/montecarlo.md)"
    )
    return [*text_table(header, rows, left_columns=3), note]
