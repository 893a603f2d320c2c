"""Grading a class: every submission of a folder against its own variant (practicum.classroom)
into one table, ``class-grades.csv`` and ``class-grades.html``, beside each graded student's
``VARIANT/grade.json`` and ``grade.html``, written whole into ``grades/`` of the class folder
(or ``--out``).

A submission is a file of the folder named by the student's roster name or by the variant
(``Иванов.txt``, ``v03.csv``; any extension; names compared in Unicode NFC, case folded). A
student has one result: pass, fail, not graded (the file could not be read, or looks like
radians, metres or another flight: the note says which and where) or missing. A trajectory that
fails its own variant but lies within the from-reference bounds of another variant's reference
solutions at the same last time is noted as looking like that variant's flight. A file whose
rows are a classmate's rows at the same times (to COPY_TOLERANCE, over at least MIN_COPY_S of
navigation), all of them or the first ones (a truncated copy), is noted as a copy of that file,
whatever its grade.
"""

import csv
import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ins_sim.exceptions import InputError
from ins_sim.files import atomic, outputs, runs, tables
from ins_sim.files.tables import time_keys
from ins_sim.practicum import classroom, grade
from ins_sim.practicum.criteria import CRITERIA, load_criteria
from ins_sim.practicum.trajectory import read_trajectory
from ins_sim.report import page, settings_tables, text
from ins_sim.scoring.nav_errors import ERROR_DECIMALS

GRADES_DIR = "grades"
CLASS_FILES = {"csv": "class-grades.csv", "html": "class-grades.html"}
SHOWN = ("horizontal_end", "vertical_end", "horizontal_from_reference", "vertical_from_reference")
"""The criteria whose values the printed table shows (the CSV and the page show all)."""
CROSS_CHECK = ("horizontal_from_reference", "vertical_from_reference")
COPY_TOLERANCE = {"deg": 1e-6, "m": 1e-2, "mps": 1e-2}
"""Largest difference, by a column's unit suffix, between a copy's numbers and the original's:
six decimals of a degree (0.1 m) and a centimetre, so that a copy written again with fewer
decimals is still one."""
MIN_COPY_S = 60.0
"""Shortest stretch of equal rows taken for a copy: at the start every trajectory sits at the
same start point, and after a minute the logs of two variants (sensor errors of other seeds,
or another flight) part by metres."""


@dataclass
class Entry:
    """One student's line of the class table."""

    student: str
    variant: str
    file: str = ""
    result: str = "missing"
    failed: list = field(default_factory=list)
    values: dict = field(default_factory=dict)
    note: str = ""


def find_submissions(folder, rows):
    """({variant: [paths]}, [paths not on the roster]) of what ``folder`` holds, hidden names
    aside: whatever bears a student's name is that student's submission, be it a file or not
    (grading then says what it is instead: a folder, a FIFO, a link out of the folder)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(folder, "no such folder of submissions")
    names = {}
    for row in rows:
        for name in (row["student"], row["variant"]):
            names[classroom.matching(name)] = row["variant"]
    found, unknown = {}, []
    for path in sorted(folder.iterdir()):
        if path.name.startswith("."):
            continue
        variant = names.get(classroom.matching(path.stem)) or names.get(
            classroom.matching(path.name)
        )
        if variant is None:
            unknown.append(path)
        else:
            found.setdefault(variant, []).append(path)
    return found, unknown


@dataclass(frozen=True)
class End:
    """A variant's reference solutions at the end of its log, for the cross-check."""

    t_key: int
    references: list


def _looks_like(last, own, ends, criteria):
    """The variant (not ``own``) within whose from-reference bounds the row ``last`` lies,
    at the end of that variant's log; None if none is."""
    judges = {c.name: c for c in criteria.items if c.name in CROSS_CHECK}
    if len(judges) < len(CROSS_CHECK):
        return None
    t_key = int(time_keys(last["t_s"].to_numpy())[0])
    for variant, end in ends.items():
        if variant == own or end.t_key != t_key:
            continue
        found = grade.from_reference(end.references, last)
        if all(judges[name].judge(*found[name])["pass"] for name in CROSS_CHECK):
            return variant
    return None


def same_rows(copy, original):
    """True when every row of the frame ``copy`` equals a row of ``original`` at the same time
    (COPY_TOLERANCE on the columns both have) and those rows span MIN_COPY_S or more."""
    keys_copy, keys_original = time_keys(copy["t_s"]), time_keys(original["t_s"])
    found = np.isin(keys_copy, keys_original)
    t_s = copy["t_s"].to_numpy()
    if not found.all() or t_s[-1] - t_s[0] < MIN_COPY_S:
        return False
    order = np.argsort(keys_original, kind="stable")
    at = order[np.searchsorted(keys_original[order], keys_copy)]
    for column in copy.columns.intersection(original.columns).drop("t_s"):
        limit = COPY_TOLERANCE[column.rsplit("_", 1)[1]]
        a = copy[column].to_numpy()
        b = original[column].to_numpy()[at]
        if not np.all(np.abs(a - b) <= limit):
            return False
    return True


def copy_notes(trajectories, students):
    """{variant: note} of the submissions that copy a classmate's (same_rows), from
    ``trajectories`` {variant: practicum.trajectory.Trajectory} and ``students`` {variant:
    name}: "a truncated copy of" when the copy holds fewer rows, "the same rows as" else."""
    notes = {}
    for variant, mine in trajectories.items():
        for other, theirs in trajectories.items():
            if other == variant or not same_rows(mine.frame, theirs.frame):
                continue
            n_mine, n_theirs = len(mine.frame), len(theirs.frame)
            what = "a truncated copy of" if n_mine < n_theirs else "the same rows as"
            t_end = float(mine.frame["t_s"].iloc[-1])
            notes[variant] = (
                f"{what} {students[other]}'s file {theirs.path.name} ({other}): its {n_mine} "
                f"rows to t = {t_end:.2f} s are that file's, which holds {n_theirs}"
            )
            break
    return notes


def grade_class(class_dir, submissions, criteria=None, out=None, force=False):
    """Grade a folder of submissions against a class's key.

    Parameters
    ----------
    class_dir : str or Path
        A class folder (practicum.classroom.make_class).
    submissions : str or Path
        The folder of the students' files (module docstring).
    criteria : str, Path or None
        A criteria file (default: practicum.criteria.DEFAULT_PATH).
    out : str, Path or None
        The folder to write (default: grades/ in the class folder), by the rule of output
        folders (files.outputs): other files there are kept, and an earlier grade that this
        one differs from is replaced only with ``force``.
    force : bool
        Replace earlier grades, and files of someone else's where the grades go.

    Returns
    -------
    (list of str, list of Path, list of str)
        What ``grade`` prints (the class table and the notes), the files written and the
        entries of ``out`` kept.
    """
    key = classroom.load_class(class_dir)
    criteria = load_criteria(criteria)
    out = Path(out) if out is not None else key.folder / GRADES_DIR
    found, unknown = find_submissions(submissions, key.rows)
    entries, files, ends, lasts, truths, trajectories = [], {}, {}, {}, {}, {}
    for row in key.rows:
        variant = row["variant"]
        entry = Entry(row["student"], variant)
        entries.append(entry)
        run_dir = key.folder / classroom.KEY_DIR / row["run"]
        if run_dir not in truths:
            truths[run_dir] = tables.read_csv(run_dir / runs.TRUTH_NAME)
        variant_key = grade.load_key(run_dir, row["imu"], truth=truths[run_dir])
        last_t = variant_key.references["manual"]["t_s"].to_numpy()[-1:]
        ends[variant] = End(int(time_keys(last_t)[0]), variant_key.references_at(last_t))
        paths = found.get(variant, [])
        if not paths:
            continue
        entry.file = ", ".join(p.name for p in paths)
        if len(paths) > 1:
            entry.result, entry.note = "not graded", "more than one file for this student"
            continue
        try:
            trajectories[variant] = read_trajectory(paths[0], within=submissions)
            result = grade.grade(variant_key, trajectories[variant], criteria)
        except InputError as exc:
            entry.result, entry.note = "not graded", str(exc)
            continue
        entry.result = "pass" if result.passed else "fail"
        entry.failed = [e["name"] for e in result.criteria if not e["pass"]]
        entry.values = {e["name"]: e["value"] for e in result.criteria}
        lasts[variant] = result.rows.iloc[[-1]]
        title = f"{row['student']} ({variant})"
        for name, data in grade.grade_bytes(variant_key, result, title).items():
            files[Path(variant) / name] = data
    for entry in entries:
        if entry.result == "fail":
            other = _looks_like(lasts[entry.variant], entry.variant, ends, criteria)
            if other is not None:
                student = next(e.student for e in entries if e.variant == other)
                entry.note = f"looks like the flight of variant {other} ({student})"
    copies = copy_notes(trajectories, {e.variant: e.student for e in entries})
    for entry in entries:
        if entry.variant in copies:
            entry.note = "; ".join(n for n in (copies[entry.variant], entry.note) if n)
    names = [c.name for c in criteria.items]
    files[Path(CLASS_FILES["csv"])] = table_csv(entries, names)
    files[Path(CLASS_FILES["html"])] = class_page(key, entries, names, criteria, unknown).encode()
    inputs = [p for paths in found.values() for p in paths]
    with outputs.folder(
        out, "grade", force=force, inputs=inputs, earlier=is_grades_dir, guarded=is_grade_file
    ) as (tmp, written):
        atomic.write_files({tmp / name: data for name, data in files.items()})
    lines = class_lines(key, submissions, entries, criteria, unknown)
    return lines, [out / CLASS_FILES["csv"], out / CLASS_FILES["html"]], written.kept


def is_grades_dir(path):
    """True for a folder of class grades written before manifests (files.outputs)."""
    return (Path(path) / CLASS_FILES["csv"]).is_file()


def is_grade_file(name):
    """True for the files of a grade (relative POSIX paths): a student's grade.json and the
    class's table, which an other grade replaces only when forced."""
    return name == CLASS_FILES["csv"] or name.endswith("/" + grade.GRADE_FILES["json"])


def value_cell(entry, name):
    return text.display(entry.values.get(name)) if name in entry.values else "-"


CSV_UNITS = {
    "m": ("m", ERROR_DECIMALS["horizontal_m"]),
    "m/s": ("mps", ERROR_DECIMALS["velocity_mps"]),
    "arcmin": ("arcmin", ERROR_DECIMALS["psi_arcmin"]),
    "s": ("s", ERROR_DECIMALS["nav_time_s"]),
}
"""A criterion's unit -> (suffix of its class-grades.csv column, decimals: errors.csv's)."""


def csv_column(name):
    """The class-grades.csv column of criterion ``name``: its name and unit suffix."""
    return f"{name}_{CSV_UNITS[CRITERIA[name][0]][0]}"


def table_csv(entries, names):
    """class-grades.csv: one row per student (csv quoting: names and notes may hold commas; a
    cell a spreadsheet would take for a formula is neutralised, tables.spreadsheet_cell), each
    criterion's column named with its unit (``horizontal_end_m``) and rounded to the decimals
    of errors.csv in that unit."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        ["student", "variant", "file", "result", "failed", *map(csv_column, names), "note"]
    )
    for e in entries:
        values = [
            f"{e.values[n]:.{CSV_UNITS[CRITERIA[n][0]][1]}f}" if e.values.get(n) is not None else ""
            for n in names
        ]
        cells = [e.student, e.variant, e.file, e.result, " ".join(e.failed), *values, e.note]
        writer.writerow([tables.spreadsheet_cell(c) for c in cells])
    return buffer.getvalue().encode("utf-8")


def class_lines(key, submissions, entries, criteria, unknown):
    """What ``grade`` prints of a class: the table, the notes, the files not on the roster."""
    graded = sum(e.result in ("pass", "fail") for e in entries)
    header = ["student", "variant", "result", "failed"] + [
        f"{n} ({criterion_unit(criteria, n)})" for n in SHOWN if criterion_unit(criteria, n)
    ]
    rows = [
        [
            e.student,
            e.variant,
            e.result.upper() if e.result == "fail" else e.result,
            " ".join(e.failed) or "-",
        ]
        + [value_cell(e, n) for n in SHOWN if criterion_unit(criteria, n)]
        for e in entries
    ]
    lines = [
        f"graded {graded} of {len(entries)} students of {key.folder} from {submissions}; "
        f"criteria: {criteria.source}"
    ] + text.text_table(header, rows, left_columns=4)
    notes = [f"  {e.student} ({e.variant}): {e.note}" for e in entries if e.note]
    if notes:
        lines += ["notes:"] + notes
    if unknown:
        lines.append(f"not on the roster: {', '.join(p.name for p in unknown)}")
    return lines


def criterion_unit(criteria, name):
    return next((c.unit for c in criteria.items if c.name == name), None)


def class_page(key, entries, names, criteria, unknown):
    """class-grades.html: the table with a link to each graded student's page beside the
    name, one number format a criterion (text.formatter), headers with their units; long
    names, files and notes wrap, so that the table fits a 1 280 px window."""
    header = ["student", "page", "variant", "result", "failed"] + [
        f"{n}, {criterion_unit(criteria, n)}" for n in names
    ]
    shows = {n: text.formatter([e.values.get(n) for e in entries]) for n in names}
    rows, links = [], {}
    for i, e in enumerate(entries):
        graded = e.result in ("pass", "fail")
        if graded:
            links[(i, 1)] = f"{e.variant}/{grade.GRADE_FILES['html']}"
        numbers = [shows[n](e.values.get(n)) if n in e.values else "-" for n in names]
        rows.append(
            [e.student, "grade" if graded else "", e.variant, e.result, " ".join(e.failed)]
            + numbers
            + [e.file, e.note]
        )
    first_number = len(header) - len(names)
    classes = {k: "num" for k in range(first_number, len(header))}
    classes.update({len(header): "wrap", len(header) + 1: "wrap"})
    table = page.html_table(
        header + ["file", "note"], rows, classes=classes, links=links, break_underscores=True
    )
    bounds = page.html_table(
        ["criterion", "what", "bound = factor x base + margin", "unit"],
        [[c.name, c.what, f"{c.factor:g} x base + {c.margin:g}", c.unit] for c in criteria.items],
    )
    extra = (
        [page.paragraph(f"Not on the roster: {', '.join(p.name for p in unknown)}")]
        if unknown
        else []
    )
    settings = [list(i) for i in settings_tables.dotted_rows(classroom.class_settings(key.folder))]
    return page.document(
        f"Class grades: {key.folder.name}",
        [
            ("Students", [table, *extra]),
            (f"Criteria ({criteria.source})", bounds),
            ("Class", page.html_table(["setting", "value"], settings)),
        ],
    )
