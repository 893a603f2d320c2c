"""Grading a student's trajectory (the manual's section 4: the comparison with the flown
trajectory, and the grade).

The trajectory is scored against the flight's truth (scoring.nav_errors) and against the
reference solutions: the package's own navigator (the manual's method) on the same log with
each of its gravity models (nav.config.Gravity). Each criterion of criteria.Criteria is
then decided at the student's last row; docs/practicum.md derives the default bounds.

A grade that fails explains what it can: an attitude that meets its criterion once psi, theta
or gamma is negated is a sign slip (psi counted toward East, as an aviation heading is), and a
trajectory that meets more criteria against another log of the run (imu.txt, imu-NAME.txt)
was navigated from that log.
"""

import functools
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.exceptions import InputError, named
from ins_sim.files import atomic, runs
from ins_sim.files.tables import json_bytes, read_json, rows_at
from ins_sim.inputs import run as run_input
from ins_sim.nav.config import Gravity, NavigatorConfig
from ins_sim.nav.start import StartPoint
from ins_sim.practicum import trajectory as student
from ins_sim.practicum.handout import log_name
from ins_sim.report import text
from ins_sim.scoring.nav_errors import row_errors, summarise

GRADE_FILES = {"json": "grade.json", "html": "grade.html"}
ANGLES = ("psi_arcmin", "theta_arcmin", "gamma_arcmin")
SIGN_SLIPS = {
    "psi_deg": "psi looks counted toward East, as an aviation heading is: the manual counts "
    "it toward West (section 2), psi = -heading",
    "theta_deg": "theta looks of the wrong sign: the manual's pitch is positive nose up",
    "gamma_deg": "gamma looks of the wrong sign: the manual's roll is positive right wing down",
}
"""Angle column -> what a trajectory whose attitude fits once that angle is negated did."""
ATTITUDE = "attitude_from_reference"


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


def longest_gap(t_s, nav_start_s, nav_end_s):
    """(length, first, last time in s) of the longest stretch of [nav_start_s, nav_end_s]
    without a row at the times ``t_s``."""
    edges = np.concatenate([[nav_start_s], np.asarray(t_s, dtype=float), [nav_end_s]])
    k = int(np.argmax(np.diff(edges)))
    return float(edges[k + 1] - edges[k]), float(edges[k]), float(edges[k + 1])


def coverage_gap_s(t_s, nav_start_s, nav_end_s):
    """The longest stretch of [nav_start_s, nav_end_s] without a row at the times ``t_s``."""
    return longest_gap(t_s, nav_start_s, nav_end_s)[0]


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
        "diagnosis": sign_slips(key, rows.iloc[[-1]], criteria, entries),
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


def sign_slips(key, last, criteria, entries):
    """What the failed attitude of the row ``last`` (a one-row frame) looks like: a line for
    the fewest angles (SIGN_SLIPS) whose negation makes the attitude criterion pass at that
    row, [] when it passes, is not graded, or no negation helps."""
    entry = next((e for e in entries if e["name"] == ATTITUDE), None)
    if entry is None or entry["pass"]:
        return []
    judge = next(c for c in criteria.items if c.name == ATTITUDE)
    references = key.references_at(last["t_s"].to_numpy())
    for count in range(1, len(SIGN_SLIPS) + 1):
        for columns in itertools.combinations(SIGN_SLIPS, count):
            flipped = last.copy()
            flipped[list(columns)] = -flipped[list(columns)]
            value, base = from_reference(references, flipped)[ATTITUDE]
            if judge.judge(value, base)["pass"]:
                names = " and ".join(c.removesuffix("_deg") for c in columns)
                return [
                    f"{SIGN_SLIPS[c]} ({ATTITUDE} would be {value:.2f} arcmin with {names} "
                    f"negated, bound {entry['bound']:.2f})"
                    for c in columns
                ]
    return []


def run_logs(run_dir):
    """The file names of a run's logs: imu.txt and every imu-NAME.txt, sorted."""
    names = [p.name for p in Path(run_dir).glob("imu*.txt") if runs.is_run_file(p.name)]
    return sorted(n for n in names if n == runs.IMU_NAME or n.startswith("imu-"))


def imu_of(name):
    """The ``imu`` value that names the log file ``name`` (None for imu.txt)."""
    if name == runs.IMU_NAME:
        return None
    return name.removeprefix("imu-").removesuffix(".txt")


def other_logs(key, trajectory, criteria, result):
    """{log file name: criteria met} of the trajectory graded against every other log of the
    run (the reference solutions of each), and the one it fits better than its own (most
    criteria met, more than against its own log; None if none)."""
    met = {key.imu_path.name: sum(e["pass"] for e in result.criteria)}
    for name in run_logs(key.run_dir):
        if name in met:
            continue
        try:
            other = grade(load_key(key.run_dir, name, truth=key.truth), trajectory, criteria)
        except InputError:
            continue
        met[name] = sum(e["pass"] for e in other.criteria)
    best = max(met, key=lambda n: (met[n], n == key.imu_path.name))
    return met, (best if met[best] > met[key.imu_path.name] else None)


def looks_like_line(name, met, total):
    """The line that says which log a trajectory was navigated from."""
    imu = imu_of(name)
    how = f"grade with {named('imu')} {imu}" if imu else f"grade without {named('imu')}"
    return f"looks like {name} ({met[name]} of {total} criteria met against it): {how}"


def earlier_grade(out):
    """What names the grade already in the folder ``out`` (its verdict, its trajectory and
    log), None when there is none."""
    path = Path(out) / GRADE_FILES["json"]
    if not path.is_file():
        return None
    try:
        found = read_json(path)
        verdict = "PASS" if found["pass"] else "FAIL"
        what = f"{verdict} of {found['trajectory']['path']} against log {found['run']['imu']}"
    except (InputError, KeyError, TypeError):
        what = "unreadable"
    return f"an earlier grade ({what})"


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
        trajectory).
    force : bool
        Replace a grade already in ``out``; without it an earlier grade is never replaced
        (InputError naming it).

    Returns
    -------
    (Grade, list of str, list of Path, list of str)
        The grade, what the command prints, the files written and the entries of ``out``
        kept (files.outputs: other files there are kept, the run's files never written over).
    """
    from ins_sim.files import outputs
    from ins_sim.practicum.criteria import load_criteria

    path = Path(trajectory_path)
    out = Path(out) if out is not None else path.parent / f"{path.stem}-grade"
    earlier = earlier_grade(out)
    if earlier is not None and not force:
        raise InputError(
            out,
            f"holds {earlier}; write this grade elsewhere with {named('out')}, or replace it with "
            f"{named('force')}",
        )
    criteria = load_criteria(criteria)
    trajectory = student.read_trajectory(trajectory_path)
    key = load_key(run_dir, imu)
    result = grade(key, trajectory, criteria)
    if not result.passed:
        met, best = other_logs(key, trajectory, criteria, result)
        result.document["other_logs"] = met
        if best is not None:
            line = looks_like_line(best, met, len(result.criteria))
            result.document["diagnosis"].insert(0, line)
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
    ) as (tmp, written):
        atomic.write_files({tmp / name: data for name, data in files.items()})
    replaced = [f"replaced the grade {out} held before: {earlier}"] if earlier else []
    return result, grade_lines(result) + replaced, [out / name for name in files], written.kept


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
        *(f"hint: {line}" for line in d["diagnosis"]),
    ]


def grade_bytes(key, result, title=None):
    """{file name: bytes} of a Grade of ``key``'s log: grade.json and grade.html."""
    from ins_sim.practicum import grade_page  # matplotlib loads only to draw

    return {
        GRADE_FILES["json"]: json_bytes(result.document),
        GRADE_FILES["html"]: grade_page.build(key, result, title).encode("utf-8"),
    }
