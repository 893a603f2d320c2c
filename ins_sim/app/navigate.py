"""``navigate``: align and navigate a run's IMU log, score it against the run's truth, and write
the result set (files.runs.RESULT_FILES): ``nav.csv`` and, with truth, ``errors.csv``,
``summary.json``, ``report.html`` and ``report.png``, all computed before any is written, then
written as one set with its manifest (``result.json``). With GNSS fixes (``gnss``) the
navigation is the aided one (app.aided_result: the error-state filter on the precise method),
and the set adds ``filter.csv``, ``updates.csv`` and with the smoother ``nav-smoothed.csv`` and
``filter-smoothed.csv``."""

import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ins_sim.app import aided_result
from ins_sim.app.outcome import Outcome, wrote_line
from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import atomic, runs, tables
from ins_sim.inputs import aiding as aiding_input
from ins_sim.inputs import run as run_input
from ins_sim.nav.config import Method, NavigatorConfig
from ins_sim.nav.navigator import Navigation
from ins_sim.report import captions, text
from ins_sim.scoring import nav_errors

REPORTED_TRUTH = ("t_s", "lat_deg", "lon_deg", "alt_m", "phase")
"""The truth columns the report draws (track, altitude, phases); once the errors are
computed, the scored truth rows keep only these, so that the rest can be freed."""


@dataclass(frozen=True)
class NavigationResult:
    """A navigated run: its input (start point, alignment time, files), the navigation, its
    score against truth.csv (None without truth), the files written (empty unless asked) and,
    for an aided navigation, what the filter adds (app.aided_result.AidedPart: its sigmas,
    biases, updates, smoothed trajectory and the shares inside 3 sigma; None without GNSS)."""

    input: run_input.NavigateInput
    navigation: Navigation
    scored: nav_errors.Scored | None
    written: tuple = ()
    aided: aided_result.AidedPart | None = None

    @property
    def frame(self):
        """The trajectory (tables.NAV_COLUMNS) indexed by the sample time t_s."""
        return self.navigation.frame.set_index("t_s")

    @property
    def errors(self):
        """Navigation minus truth (nav_errors.ERROR_COLUMNS) indexed by t_s; None without truth."""
        return None if self.scored is None else self.scored.errors.set_index("t_s")

    def settings(self, name=None):
        """The navigator's settings as summary.json and the report record them."""
        return self.navigation.config.settings(name=name, imu=self.input.imu_path.name)

    @property
    def lines(self):
        """What ``navigate`` prints of the result: text.navigation_lines and, when scored, the
        summary table and the note on a diverging free vertical channel."""
        lines = text.navigation_lines(self.input, self.navigation)
        if self.aided is not None:
            lines += self.aided.setting_lines()
        if self.scored is None:
            return lines
        note = captions.note_lines(self.input.settings, self.settings(), self.scored)
        shares = self.aided.share_lines() if self.aided is not None else []
        return lines + text.format_summary(self.scored.summary) + note + shares


def navigate(
    run_or_log=None,
    *,
    imu=None,
    lat_deg=None,
    lon_deg=None,
    alt_m=None,
    config=None,
    out=None,
    name=None,
    write=False,
    report=True,
    gnss=None,
    gnss_sigma_m=None,
    gnss_vel_sigma_mps=None,
    imu_model=None,
    smooth=False,
    force=False,
    **settings,
):
    """Align and navigate a run's IMU log, and score it when the run has truth; with GNSS
    fixes, the aided navigation (error-state Kalman filter, docs/filter.md).

    Parameters
    ----------
    run_or_log : str, Path or None
        A run directory (imu.txt, run.json, truth.csv) or a bare IMU log; None: the newest
        run under runs/.
    imu : str or None
        File name of the log inside the run directory (default imu.txt), e.g. imu-tactical.txt.
    lat_deg, lon_deg, alt_m : float or None
        Start point (deg, deg, m above the ellipsoid); default from run.json (required for a
        bare log).
    config : nav.config.NavigatorConfig or None
        The navigator's settings; its align_s None takes run.json's (180 s for a bare log).
    out, name : str or None
        Folder of the result files (default: the run directory) and the result's name
        (nav-NAME.csv ...); used when ``write`` is True.
    write, report : bool
        Write the result files; with truth, include report.html and report.png.
    gnss : str, Path or None
        GNSS fixes to aid the navigation with: a NAME of the run's gnss-NAME.csv (``gnss`` is
        gnss.csv) or the path of a GNSS file (docs/formats.md). Aided navigation runs the
        precise method: it is the default then, and method "manual" is refused.
    gnss_sigma_m : (float, float) or None
        The filter's white GNSS position sigma, horizontal per axis and vertical, m, over the
        one run.json records for the file (the file's per-row sigmas override both).
    gnss_vel_sigma_mps : float or None
        The filter's white GNSS velocity sigma per axis, m/s, likewise.
    imu_model : str, Path or None
        The filter's IMU model: a preset name (sensors.presets) or a YAML file of sensor-error
        keys; default: the settings run.json records for the log (imu-NAME.txt).
    smooth : bool
        Also run the RTS smoother: nav-NAME-smoothed.csv and filter-NAME-smoothed.csv.
    force : bool
        With ``write``, replace files at the result's paths that its manifest does not list
        (another's, files.runs.refuse_foreign); without it they are refused before navigating.
    **settings
        Fields of NavigatorConfig (method="precise", gravity="jsbsim", ...) over ``config``.

    Returns
    -------
    NavigationResult
    """
    config = _config(config, settings, gnss)
    _check_aiding_parameters(gnss, gnss_sigma_m, gnss_vel_sigma_mps, imu_model, smooth)
    inp = run_input.resolve(
        run_or_log,
        imu=imu,
        lat_deg=lat_deg,
        lon_deg=lon_deg,
        alt_m=alt_m,
        align_s=config.align_s,
        out=out,
    )
    paths = runs.result_paths(inp.out_dir, name)
    if write:
        runs.refuse_foreign(paths.values(), runs.result_owned(inp.out_dir, name), force)
    aiding = (
        None
        if gnss is None
        else aiding_input.resolve(inp, gnss, gnss_sigma_m, gnss_vel_sigma_mps, imu_model)
    )
    log, truth = run_input.read(inp)
    if aiding is None:
        navigation = run_input.navigate_run(inp, log, truth, config)
    else:
        filtered, used = aided_result.run_filter(inp, log, truth, config, aiding, smooth)
        navigation = filtered.navigation
    del log
    scored = score_input(inp, navigation, truth)
    aided = (
        None if aiding is None else aided_result.aided_part(filtered, aiding, used, truth, scored)
    )
    del truth  # the scored rows keep what the report draws; the rest is freed before writing
    result = NavigationResult(inp, navigation, scored, aided=aided)
    if write:
        result = replace(result, written=tuple(write_results(result, name=name, report=report)))
    return result


def _config(config, settings, gnss):
    """The NavigatorConfig of ``config`` with the fields ``settings`` over it; with ``gnss``
    the precise method unless one is given, and InputError for the manual one (the filter's
    error model is that of the precise strapdown method)."""
    if gnss is not None and config is None and "method" not in settings:
        settings = {**settings, "method": Method.PRECISE}
    config = replace(config or NavigatorConfig(), **settings)
    if gnss is not None and config.method != Method.PRECISE:
        raise InputError(
            Parameter("method"),
            f"aided navigation ({named('gnss')}) runs on the precise method; leave out "
            f"method {config.method.label} or give precise",
        )
    return config


def _check_aiding_parameters(gnss, gnss_sigma_m, gnss_vel_sigma_mps, imu_model, smooth):
    """InputError for a parameter of aided navigation given without ``gnss``."""
    if gnss is not None:
        return
    for key, value in (
        ("gnss_sigma_m", gnss_sigma_m),
        ("gnss_vel_sigma_mps", gnss_vel_sigma_mps),
        ("imu_model", imu_model),
        ("smooth", smooth or None),
    ):
        if value is not None:
            raise InputError(
                Parameter(key), f"is a setting of aided navigation: give {named('gnss')} too"
            )


def score_input(inp, navigation, truth):
    """The navigation scored against the run's truth (nav_errors.score), or None without
    truth; its truth rows keep REPORTED_TRUTH only."""
    if truth is None:
        return None
    scored = nav_errors.score(truth, navigation.frame, inp.truth_path)
    kept = [c for c in REPORTED_TRUTH if c in scored.truth_rows.columns]
    return replace(scored, truth_rows=scored.truth_rows[kept])


def result_files(result, name=None, report=True):
    """{path: content} of a result set (bytes, or the CSV tables' chunks, formatted as they are
    written): nav.csv and, when it was scored, errors.csv, summary.json and, unless ``report``
    is False, report.html and report.png. The manifest is added by write_results."""
    inp, scored = result.input, result.scored
    paths = runs.result_paths(inp.out_dir, name)
    _check_finite(inp, result.navigation.frame)
    files = {paths["nav"]: tables.csv_chunks(result.navigation.frame)}
    aided = result.aided
    if aided is not None:
        files.update(_aided_files(aided, paths, inp))
    if scored is None:
        return files
    navigation = result.settings(name)
    document = {
        "navigation": navigation,
        "truth_csv": os.path.relpath(inp.truth_path, inp.out_dir),
        "scenario": inp.settings.get("scenario"),
        "start": inp.settings.get("start"),
        **scored.summary,
    }
    if aided is not None:
        document["aided"] = aided.summary()
    files[paths["errors"]] = tables.csv_chunks(scored.errors, nav_errors.ERROR_DECIMALS)
    files[paths["summary"]] = tables.json_bytes(document)
    if report:
        from ins_sim.report import page  # matplotlib loads only when there is a report to draw

        page_text, png = page.build(scored, inp.settings, navigation, aided=aided)
        files[paths["report_html"]] = page_text.encode("utf-8")
        files[paths["report_png"]] = png
    return files


def _aided_files(aided, paths, inp):
    """{path: chunks} of the filter's files: filter.csv, updates.csv and, with the smoother,
    nav-smoothed.csv and filter-smoothed.csv."""
    filter_table = aided.filter_table
    files = {
        paths["filter"]: tables.csv_chunks(
            filter_table, aided_result.filter_decimals(filter_table.columns)
        ),
        paths["updates"]: tables.csv_chunks(aided.updates_table, {"nis": 6}),
    }
    smoothed = aided.filtered.smoothed
    if smoothed is not None:
        _check_finite(inp, smoothed.frame)
        files[paths["smoothed"]] = tables.csv_chunks(smoothed.frame)
        sigma = aided.filtered.smoothed_sigma
        files[paths["smoothed_filter"]] = tables.csv_chunks(
            sigma, aided_result.filter_decimals(sigma.columns)
        )
    return files


def _check_finite(inp, frame):
    """InputError, and nothing written, if the navigation diverged to non-finite numbers."""
    values = frame.to_numpy(dtype=np.float64)
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        t_s = frame["t_s"].iloc[int(np.flatnonzero(bad)[0])]
        raise InputError(
            inp.imu_path,
            f"the navigation diverged to non-finite values at t = {t_s:.2f} s; nothing written",
        )


def write_results(result, name=None, report=True):
    """Write the result set (result_files) as one step (files.atomic.write_files): the
    manifest goes first, and files of an earlier set of the same name that this one does not
    have (a report.html after --no-report) are removed with it; an aided navigation's manifest
    records its GNSS file, noise, IMU model and filter settings (``aided``). Returns the paths
    written."""
    inp = result.input
    paths = runs.result_paths(inp.out_dir, name)
    files = result_files(result, name, report)
    atomic.clean_leftovers(inp.out_dir)
    stale = [p for p in paths.values() if p not in files and p != paths["manifest"] and p.exists()]
    identity = {"name": name, "imu": inp.imu_path.name, "flight_id": inp.flight_id}
    if result.aided is not None:
        identity["aided"] = result.aided.record()

    def manifest(listed):
        return runs.manifest_bytes(listed, identity)

    return atomic.write_files(files, remove=stale, manifest=(paths["manifest"], manifest))


def run(
    run_or_log=None,
    *,
    imu=None,
    lat_deg=None,
    lon_deg=None,
    alt_m=None,
    config=None,
    out=None,
    name=None,
    report=True,
    force=False,
    **aiding,
):
    """The ``navigate`` command: navigate (with the parameters of ``navigate``, ``aiding``
    its GNSS ones), write the result set, and say what it found, what it wrote and which page
    to open."""
    result = navigate(
        run_or_log,
        imu=imu,
        lat_deg=lat_deg,
        lon_deg=lon_deg,
        alt_m=alt_m,
        config=config,
        out=out,
        name=name,
        write=True,
        report=report,
        force=force,
        **aiding,
    )
    pages = [f"open {p}" for p in result.written if Path(p).suffix == ".html"]
    return Outcome([*result.lines, wrote_line(result.written), *pages], result.written)
