"""Grading a student's trajectory (the manual's section 4: the comparison with the flown
trajectory, and the grade).

The trajectory is scored against the flight's truth (scoring.nav_errors) and against the
reference solutions: the package's own navigator (the manual's method) on the same log with
each of its gravity models (nav.config.Gravity). Each criterion of criteria.Criteria is
then decided at the student's last row; docs/practicum.md derives the default bounds.
"""

import functools
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.exceptions import InputError
from ins_sim.files import atomic, runs
from ins_sim.files.tables import json_bytes, rows_at
from ins_sim.inputs import run as run_input
from ins_sim.nav.config import Gravity, NavigatorConfig
from ins_sim.nav.start import StartPoint
from ins_sim.practicum import trajectory as student
from ins_sim.practicum.handout import log_name
from ins_sim.report import text
from ins_sim.scoring.nav_errors import row_errors, summarise

GRADE_FILES = {"json": "grade.json", "html": "grade.html"}
ANGLES = ("psi_arcmin", "theta_arcmin", "gamma_arcmin")


@dataclass(frozen=True)
class Key:
    """What grading the trajectories of one log takes: the run, its start point, the log's
    sample times, the truth and the reference solutions ({gravity label: navigation frame})."""

    run_dir: Path
    imu_path: Path
    settings: dict
    start: StartPoint
    align_s: float
    log_t_s: np.ndarray
    truth: pd.DataFrame
    references: dict

    @property
    def nav_start_s(self):
        """The first sample time of navigation, the end of the alignment."""
        return float(self.references[Gravity.MANUAL.label]["t_s"].iloc[0])

    @property
    def nav_end_s(self):
        return float(self.log_t_s[-1])

    @functools.cached_property
    def reference_errors(self):
        """{gravity: the reference solution's errors against the truth at every sample}."""
        return {
            gravity: row_errors(self.truth_at(frame["t_s"]), frame, self.nav_start_s)
            for gravity, frame in self.references.items()
        }

    @functools.cached_property
    def reference_summaries(self):
        """{gravity: nav_errors.summarise of reference_errors}."""
        return {gravity: summarise(err) for gravity, err in self.reference_errors.items()}

    def references_at(self, t_s):
        """The reference solutions' rows at the sample times ``t_s``, one frame each."""
        return [
            frame.iloc[rows_at(frame, t_s, self.imu_path, "reference", "every sample")]
            for frame in self.references.values()
        ]

    def truth_at(self, t_s):
        """The truth's rows at the sample times ``t_s``, indexed from 0."""
        where = self.run_dir / runs.TRUTH_NAME
        k = rows_at(self.truth, t_s, where, "truth", "the truth holds every sample time")
        return self.truth.iloc[k].reset_index(drop=True)


def load_key(run_dir, imu=None, truth=None):
    """Read a run (its log ``imu``, see log_name; run.json; truth.csv, checked to be the log's
    own: inputs.run.read) and navigate the log with every gravity model (the manual's method
    from its alignment, inputs.run.navigate_run).

    Parameters
    ----------
    run_dir : str or Path
        A run directory with truth.csv.
    imu : str or None
        The log the student was given (log_name).
    truth : DataFrame or None
        The run's truth.csv when already read (the variants of a class share a flight).

    Returns
    -------
    Key
    """
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise InputError(run_dir, "no such run directory")
    inp = run_input.resolve(run_dir, imu=log_name(imu))
    if inp.truth_path is None:
        raise InputError(run_dir, f"no {runs.TRUTH_NAME}: grading compares with the flight")
    log, truth = run_input.read(inp, truth_extra=None, truth=truth)
    references = {
        gravity.label: run_input.navigate_run(
            inp, log, truth, NavigatorConfig(gravity=gravity)
        ).frame
        for gravity in Gravity
    }
    return Key(
        run_dir, inp.imu_path, inp.settings, inp.start, inp.align_s, log.t_s, truth, references
    )


@dataclass(frozen=True)
class Grade:
    """A graded trajectory: the verdict, the criteria's entries, grade.json's document, and
    what the page draws (the student's rows, their errors against the truth, the truth at
    their times)."""

    passed: bool
    criteria: list
    document: dict
    trajectory: student.Trajectory
    rows: pd.DataFrame
    errors: pd.DataFrame
    truth_rows: pd.DataFrame


def coverage_gap_s(t_s, nav_start_s, nav_end_s):
    """The longest stretch of [nav_start_s, nav_end_s] without a row at the times ``t_s``."""
    edges = np.concatenate([[nav_start_s], np.asarray(t_s, dtype=float), [nav_end_s]])
    return float(np.max(np.diff(edges)))


def differences(a, b):
    """Differences of the one-row frames ``b`` from ``a`` (nav_errors.row_errors, b minus a):
    (horizontal m, |vertical| m, |dV| m/s, largest |angle| arcmin)."""
    d = row_errors(a, b, 0.0).iloc[0]
    return (
        float(d["horizontal_m"]),
        abs(float(d["up_m"])),
        float(d["velocity_mps"]),
        float(np.max(np.abs(d[list(ANGLES)].to_numpy(dtype=float)))),
    )


FROM_REFERENCE = ("horizontal", "vertical", "velocity", "attitude")


def from_reference(references, last):
    """{NAME_from_reference: (value, base)} of the row ``last`` (a one-row frame): its
    distance from the nearest of the reference rows ``references`` (one-row frames at its
    time), and the largest distance between two of them (differences' four quantities)."""
    found = [differences(r, last) for r in references]
    spread = [differences(a, b) for a, b in itertools.combinations(references, 2)]
    return {
        f"{name}_from_reference": (min(d[k] for d in found), max(s[k] for s in spread))
        for k, name in enumerate(FROM_REFERENCE)
    }


def measures(key, last):
    """{criterion: (value, base)} of the row ``last`` (a one-row frame) of a trajectory."""
    t_end = last["t_s"].to_numpy()
    true = key.truth_at(t_end)
    references = key.references_at(t_end)
    student_vs_truth = differences(true, last)
    refs_vs_truth = [differences(true, r) for r in references]
    out = {
        f"{name}_end": (student_vs_truth[k], max(r[k] for r in refs_vs_truth))
        for k, name in enumerate(FROM_REFERENCE[:2])
    }
    out.update(from_reference(references, last))
    return out


def grade(key, trajectory, criteria):
    """Grade a trajectory against a key.

    Parameters
    ----------
    key : Key
    trajectory : practicum.trajectory.Trajectory
    criteria : practicum.criteria.Criteria

    Returns
    -------
    Grade

    Raises
    ------
    InputError
        The trajectory's rows are not on the log's sample times, or it looks like radians,
        like metres East and North, or like another flight (trajectory.match).
    """
    rows, left_out = student.match(trajectory, key.log_t_s, key.nav_start_s, key.truth, key.start)
    t_s = rows["t_s"].to_numpy()
    truth_rows = key.truth_at(t_s)
    errors = row_errors(truth_rows, rows, key.nav_start_s)
    found = measures(key, rows.iloc[[-1]])
    found["coverage"] = (coverage_gap_s(t_s, key.nav_start_s, key.nav_end_s), 0.0)
    entries = [c.judge(*found[c.name]) for c in criteria.applicable(trajectory.columns)]
    passed = all(e["pass"] for e in entries)
    document = {
        "pass": passed,
        "criteria": entries,
        "trajectory": {
            "path": str(trajectory.path),
            "rows": len(trajectory.frame),
            "columns": trajectory.columns,
            "header": trajectory.header,
            "rows_graded": len(rows),
            "rows_in_alignment_left_out": left_out,
            "t_first_s": float(t_s[0]),
            "t_last_s": float(t_s[-1]),
        },
        "run": {
            "run_dir": str(key.run_dir),
            "imu": key.imu_path.name,
            "scenario": key.settings.get("scenario"),
            "start": key.settings.get("start"),
            "align_s": key.align_s,
            "nav_start_s": key.nav_start_s,
            "nav_end_s": key.nav_end_s,
        },
        "criteria_file": criteria.source,
        "student": summarise(errors),
        "references": key.reference_summaries,
        "reference_navigation": {
            gravity.label: NavigatorConfig(gravity=gravity, align_s=key.align_s).settings()
            for gravity in Gravity
        },
    }
    return Grade(passed, entries, document, trajectory, rows, errors, truth_rows)


def grade_files(run_dir, trajectory_path, imu=None, criteria=None, out=None, force=False):
    """Grade a trajectory file against a run and write grade.json and grade.html (the
    ``grade RUN TRAJECTORY`` command).

    Parameters
    ----------
    run_dir : str or Path
        The run directory of the flight.
    trajectory_path : str or Path
        The student's file (practicum.trajectory).
    imu : str or None
        The log the student was given (log_name; default imu.txt).
    criteria : str, Path or None
        A criteria file (default: practicum.criteria.DEFAULT_PATH).
    out : str, Path or None
        The folder of grade.json and grade.html (default: TRAJECTORY-STEM-grade beside the
        trajectory), by the rule of output folders (files.outputs): other files there are
        kept, and an earlier grade.json this one differs from is replaced only with ``force``.
    force : bool
        Replace an earlier grade, and files of someone else's where the grade goes.

    Returns
    -------
    (Grade, list of str, list of Path, list of str)
        The grade, what the command prints, the files written and the entries of ``out``
        kept.
    """
    from ins_sim.files import outputs
    from ins_sim.practicum.criteria import load_criteria

    criteria = load_criteria(criteria)
    trajectory = student.read_trajectory(trajectory_path)
    key = load_key(run_dir, imu)
    result = grade(key, trajectory, criteria)
    path = Path(trajectory_path)
    out = Path(out) if out is not None else path.parent / f"{path.stem}-grade"
    files = grade_bytes(key, result)
    run_dir = Path(run_dir)
    inputs = [path, key.imu_path, run_dir / runs.TRUTH_NAME, run_dir / runs.SETTINGS_NAME]
    with outputs.folder(
        out,
        "grade",
        force=force,
        inputs=inputs,
        earlier=lambda folder: (folder / GRADE_FILES["json"]).is_file(),
        planned=list(files),
        guarded=lambda name: name == GRADE_FILES["json"],
    ) as (tmp, written):
        atomic.write_files({tmp / name: data for name, data in files.items()})
    return result, grade_lines(result), [out / name for name in files], written.kept


def cell(value):
    """A table cell of a criterion's value or bound."""
    return text.display(value)


def criteria_table(entries):
    """Text lines of the criteria of a grade, aligned."""
    header = ["criterion", "value", "bound", "unit", "result"]
    rows = [
        [e["name"], cell(e["value"]), cell(e["bound"]), e["unit"], "pass" if e["pass"] else "FAIL"]
        for e in entries
    ]
    return text.text_table(header, rows)


def verdict(entries):
    """One line: PASS, or FAIL and the criteria not met."""
    failed = [e["name"] for e in entries if not e["pass"]]
    if not failed:
        return f"PASS: all {len(entries)} criteria met"
    return f"FAIL: {len(failed)} of {len(entries)} criteria not met ({', '.join(failed)})"


def grade_lines(result):
    """What ``grade`` prints of a Grade."""
    d = result.document
    tr, run = d["trajectory"], d["run"]
    left = (
        f" ({tr['rows_in_alignment_left_out']} rows within the alignment left out)"
        if tr["rows_in_alignment_left_out"]
        else ""
    )
    return [
        f"graded {tr['path']}: {tr['rows_graded']} rows of {tr['columns']} columns, t = "
        f"{tr['t_first_s']:.2f} to {tr['t_last_s']:.2f} s{left}",
        f"against {run['run_dir']} (log {run['imu']}): navigation t = {run['nav_start_s']:.2f} "
        f"to {run['nav_end_s']:.2f} s; references: the package's navigator with gravity "
        f"{', '.join(Gravity.labels())}; criteria: {d['criteria_file']}",
        *criteria_table(result.criteria),
        verdict(result.criteria),
    ]


def grade_bytes(key, result, title=None):
    """{file name: bytes} of a Grade of ``key``'s log: grade.json and grade.html."""
    from ins_sim.practicum import grade_page  # matplotlib loads only to draw

    return {
        GRADE_FILES["json"]: json_bytes(result.document),
        GRADE_FILES["html"]: grade_page.build(key, result, title).encode("utf-8"),
    }
