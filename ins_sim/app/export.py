"""``export``: a run's truth and navigated track, with their heights, as KML for Google Earth and
GPX for any GPS tool (rendered by report.export), both written whole or neither."""

from pathlib import Path

import numpy as np

from ins_sim.app.outcome import Outcome, wrote_line
from ins_sim.exceptions import InputError, named
from ins_sim.files import atomic, outputs, runs, tables
from ins_sim.report.export import gpx_bytes, keep_rows, kml_bytes, points


def tracks(run_dir, nav_name=None):
    """(title, {label: points}, [(name, point)]) of a run directory: the truth and the
    navigated track (nav.csv, or nav-NAME.csv with ``nav_name``; left out when there is no
    nav.csv and no name was given) and the marks start, lift-off and ends."""
    run_dir = Path(run_dir)
    truth_path = run_dir / runs.TRUTH_NAME
    if not run_dir.is_dir() or not truth_path.is_file():
        raise InputError(run_dir, f"not a run directory with {runs.TRUTH_NAME}")
    settings = runs.read_settings(run_dir)
    truth = tables.read_csv(truth_path)
    liftoff = settings.get("liftoff")
    liftoff_s = liftoff.get("t_s") if isinstance(liftoff, dict) else None
    truth_index = keep_rows(truth["t_s"].to_numpy(), keep_t_s=[liftoff_s])
    lines = {"truth": points(truth, truth_index)}
    marks = [("start", lines["truth"][0])]
    if isinstance(liftoff_s, int | float):
        at = int(np.searchsorted(truth["t_s"].to_numpy(), liftoff_s - 1e-9))
        if at < len(truth):
            marks.append(("lift-off", points(truth, [at])[0]))
    marks.append(("end, truth", lines["truth"][-1]))
    nav_path = runs.result_paths(run_dir, nav_name, "nav_name")["nav"]
    if nav_path.is_file():
        nav = tables.read_csv(nav_path)
        label = "navigation" if nav_name is None else f"navigation {nav_name}"
        lines[label] = points(nav, keep_rows(nav["t_s"].to_numpy()))
        marks.append((f"end, {label}", lines[label][-1]))
    elif nav_name is not None:
        raise InputError(
            nav_path,
            f"no such navigation result; navigate the run with {named('name')} {nav_name} first",
        )
    title = f"{settings.get('scenario') or run_dir.name}: " + " and ".join(lines)
    return title, lines, marks


def run(run_dir=None, *, nav_name=None, kml=None, gpx=None):
    """Write the run's tracks (tracks) as KML to ``kml`` and/or GPX to ``gpx``, both whole or
    neither.

    Parameters
    ----------
    run_dir : str, Path or None
        A run directory (truth.csv, run.json, nav.csv or nav-NAME.csv); None: the newest run.
    nav_name : str or None
        The navigation result to export: nav-NAME.csv; None: nav.csv where there is one.
    kml, gpx : str, Path or None
        Files to write; at least one.
    """
    if kml is None and gpx is None:
        raise InputError("export", f"give {named('kml')} FILE or {named('gpx')} FILE (or both)")
    run_dir = runs.latest_run() if run_dir is None else Path(run_dir)
    outputs.check_not_inputs(
        [p for p in (kml, gpx) if p is not None],
        [
            run_dir / runs.TRUTH_NAME,
            run_dir / runs.SETTINGS_NAME,
            runs.result_paths(run_dir, nav_name, "nav_name")["nav"],
        ],
        elsewhere="give another file to write",
    )
    title, lines, marks = tracks(run_dir, nav_name)
    files = {}
    if kml is not None:
        files[Path(kml)] = kml_bytes(title, lines, marks)
    if gpx is not None:
        files[Path(gpx)] = gpx_bytes(title, lines, marks)
    atomic.write_files(files)
    said = [f"{label}: {len(pts)} points" for label, pts in lines.items()]
    if len(lines) == 1:
        said.append(f"no {runs.RESULT_FILES['nav']} in {run_dir}: run navigate for its track")
    return Outcome([*said, wrote_line(files)], files)
