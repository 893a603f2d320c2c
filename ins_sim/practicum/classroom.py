"""A class of variants: one per student, with its hand-out and the teacher's key, and the
grading of a folder of submissions into one class table (docs/practicum.md, "A class").

A class folder holds

    README.txt             what the folder holds, for the teacher
    handouts/vNN/          imu.txt, start.txt, README.txt: what student NN receives
    key/roster.csv         student, variant, hand-out, run, log, seed, preset, heading
    key/class.json         how the class was made
    key/runs/RUN/          run directories: imu.txt (ideal), truth.csv, run.json (each
                           variant's sensor errors under sensor_errors.vNN), imu-vNN.txt

Variant NN's log is the run's ideal log with the preset's sensor errors drawn with the seed
SeedSequence([seed, NN]) (so that classes made with different seeds share no log); a class
made from a scenario may also turn the start heading by NN - 1 times a step.
"""

import csv
import io
import re
import unicodedata
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ins_sim.constants import MAX_FLIGHT_S
from ins_sim.exceptions import JOINERS, InputError, Parameter, is_control, named
from ins_sim.files import atomic, checks, imu_log, outputs, runs, tables
from ins_sim.files.bounded import check_lines, open_error, read_settings_text
from ins_sim.practicum.handout import HANDOUT_FILES, handout_files

DEFAULT_PRESET = "tactical"
"""A tactical-grade IMU (sensors.presets): the variants' reference solutions part by hundreds
of metres within minutes, far more than the grading margins (criteria.yaml), so that the
trajectory of another variant's log fails and is recognised (the navigation grade parts them
by tens of metres on the take-off, no more than the margins)."""
ROSTER_NAME = "roster.csv"
ROSTER_COLUMNS = ("student", "variant", "handout", "run", "imu", "seed", "preset", "heading_deg")
CLASS_JSON = "class.json"
KEY_DIR, HANDOUTS_DIR, RUNS_DIR = "key", "handouts", "runs"
MAX_STUDENTS = 500
MAX_STUDENT_NAME_CHARS = 100
VARIANT = re.compile(r"[vV][0-9]+")
"""Variants are v01, v02, ...: a submission is named by its student's name or by this."""

CLASS_README = """\
A class of {n} variants made by ins_sim ({source}).

  handouts/vNN/   give each student the folder of their variant (key/roster.csv says whose);
                  it holds the log, the start point and the task, nothing of the flight itself.
  key/            the teacher's key: keep it. roster.csv maps students to variants; runs/
                  holds the flights' truth and every variant's log.

Collect the trajectories in a folder, one file per student named by the student's name or the
variant (vNN.txt), and grade them all:

    python -m ins_sim grade {folder} SUBMISSIONS_DIR
"""


def variant_seed(seed, number):
    """The seed of variant ``number`` (1, 2, ...) of a class made with ``seed``: the first
    word of numpy's SeedSequence([seed, number]), so that classes of different seeds share no
    variant."""
    return int(np.random.SeedSequence([seed, number]).generate_state(1)[0])


def name_problem(name):
    """Why ``name`` (blanks collapsed) is no student's name, or None: a name holds a letter of
    any script and no control or format character (exceptions.is_control), but for the
    zero-width non-joiner and joiner inside a word (between two letters or marks, as Persian
    and Indic scripts write them)."""
    if not any(unicodedata.category(c).startswith("L") for c in name):
        return "the name holds no letter"
    for k, c in enumerate(name):
        if c in JOINERS:
            inside = 0 < k < len(name) - 1 and all(
                unicodedata.category(x)[0] in "LM" for x in (name[k - 1], name[k + 1])
            )
            if not inside:
                return f"the name holds a joiner ({c!r}) outside a word"
        elif is_control(c):
            return f"the name holds the control character {c!r}"
    return None


def read_roster(path):
    """Student names of a roster file: one name a line (UTF-8, any language), blank lines
    skipped; InputError naming the line for a name given twice, too long, not a name
    (name_problem) or named like a variant, and naming the file for more than MAX_STUDENTS."""
    path = Path(path)
    check_lines(path)
    names = []
    for number, line in enumerate(read_settings_text(path).splitlines(), start=1):
        name = " ".join(line.split())
        if not name:
            continue
        where = f"{path}:{number}"
        if len(name) > MAX_STUDENT_NAME_CHARS:
            raise InputError(where, f"a name of more than {MAX_STUDENT_NAME_CHARS} characters")
        problem = name_problem(name)
        if problem is not None:
            raise InputError(where, problem)
        if VARIANT.fullmatch(name):
            raise InputError(where, f"{name!r} is how variants are named; give the student's name")
        if matching(name) in {matching(n) for n in names}:
            raise InputError(where, f"{name!r} is on the roster twice")
        names.append(name)
        if len(names) > MAX_STUDENTS:
            raise InputError(
                where, f"name {len(names)}: a class has at most {MAX_STUDENTS} students"
            )
    if not names:
        raise InputError(path, "holds no names (one student's name a line)")
    return names


def student_names(students, roster):
    """The class's names: the roster's (read_roster, which bounds them), or student-01 ...
    student-NN for ``students`` from 1 to MAX_STUDENTS."""
    if students is not None and (
        isinstance(students, bool)
        or not isinstance(students, int)
        or not 1 <= students <= MAX_STUDENTS
    ):
        raise InputError(
            Parameter("students"),
            f"expected 1 to {MAX_STUDENTS} students, found {checks.shown(students)}",
        )
    if roster is not None:
        names = read_roster(roster)
        if students is not None and students != len(names):
            raise InputError(
                roster, f"holds {len(names)} names, but {named('students')} asks for {students}"
            )
        return names
    if students is None:
        raise InputError(
            "class",
            f"give the number of students ({named('students')} N) or a {named('roster')}",
        )
    return [f"student-{k:02d}" for k in range(1, students + 1)]


def matching(text):
    """How names and file stems are compared: Unicode NFC, case folded, blanks collapsed."""
    return " ".join(unicodedata.normalize("NFC", text).casefold().split())


def is_class_dir(path):
    """True for a class folder written before manifests (files.outputs): its roster."""
    return (Path(path) / KEY_DIR / ROSTER_NAME).is_file()


def _flights(source, names, heading_step_deg, duration_s):
    """(run name, heading or None, how to make it) of each variant's flight: a run directory
    is copied, a scenario flown once per start heading."""
    path = Path(source)
    if path.is_dir():
        if not (path / runs.IMU_NAME).is_file():
            raise InputError(path, f"no {runs.IMU_NAME}: not a run directory")
        if heading_step_deg:
            raise InputError(
                Parameter("heading_step_deg"),
                "turns the start heading of a scenario, and a run is flown",
            )
        if duration_s is not None:
            raise InputError(
                Parameter("duration_s"), "cuts a scenario's flight short, and a run is flown"
            )
        name = checks.check_name(path.resolve().name, path, "run name")
        return [(name, None, path)] * len(names)
    from ins_sim.flight.scenario import load_scenario  # JSBSim loads only to fly

    scenario = load_scenario(source)
    base = scenario.start.heading_deg
    out = []
    for k in range(len(names)):
        heading = round((base + k * heading_step_deg) % 360.0, 6)
        name = scenario.name if not heading_step_deg else f"{scenario.name}-hdg{heading:g}"
        out.append((name, heading, scenario))
    return out


def _write_flight_run(run_dir, how, heading, duration_s):
    """Write the run of a variant's flight into ``run_dir``: copy a run's imu.txt, truth.csv
    and run.json, or fly a scenario with the start heading ``heading``."""
    if isinstance(how, Path):
        files = {}
        for name in (runs.IMU_NAME, runs.TRUTH_NAME, runs.SETTINGS_NAME):
            try:
                files[run_dir / name] = (how / name).read_bytes()
            except OSError as exc:
                raise open_error(how / name, exc) from None
        atomic.write_files(files)
        return
    from ins_sim.flight import fly as flying

    scenario = replace(how, start=replace(how.start, heading_deg=heading), sensor_errors=())
    flying.write_flight(flying.fly(scenario, duration_s=duration_s), run_dir)


def _add_variants(run_dir, variants, errors, preset):
    """Write imu-vNN.txt of each (variant, seed) into a run and record them in its run.json
    (which then lists only these)."""
    from ins_sim.sensors.error_model import corrupt_log, record

    settings = runs.read_settings(run_dir)
    rate_hz = runs.rate_hz_of(settings, run_dir / runs.SETTINGS_NAME)
    log = imu_log.read_log(run_dir / runs.IMU_NAME, rate_hz=rate_hz)
    entries = {}
    for variant, seed in variants:
        name = runs.corrupted_name(variant)
        imu_log.write_log(run_dir / name, corrupt_log(log, errors, seed, where=run_dir / name))
        entries[variant] = record(errors, seed, name, preset)
    settings["sensor_errors"] = entries
    tables.write_json(run_dir / runs.SETTINGS_NAME, settings)


def make_class(
    source,
    out,
    students=None,
    roster=None,
    preset=DEFAULT_PRESET,
    seed=0,
    heading_step_deg=0.0,
    duration_s=None,
    force=False,
):
    """Make a class folder (module docstring), written whole or not at all, by the rule of
    output folders (files.outputs: what else it holds, a teacher's submissions/ and grades/,
    is kept).

    Parameters
    ----------
    source : str or Path
        A run directory (its flight for every variant) or a scenario (a packaged name or a
        YAML file), flown here.
    out : str or Path
        The class folder to write.
    students : int or None
        Number of students (default: the roster's length).
    roster : str, Path or None
        A file of student names, one a line.
    preset : str
        The sensor-error preset each variant draws from (sensors.presets.PRESETS).
    seed : int
        The class's seed (variant_seed).
    heading_step_deg : float
        For a scenario: variant NN starts at the scenario's heading + (NN - 1) x step.
    duration_s : float or None
        For a scenario: stop this many seconds after the alignment (flight.fly).
    force : bool
        Replace files of someone else's in ``out`` where the class's files go.

    Returns
    -------
    (list of str, list of str)
        What ``class`` prints (the roster as a table), and the entries of ``out`` kept.
    """
    from ins_sim.sensors.error_model import errors_from_mapping

    seed = checks.check_seed(seed, Parameter("seed"))
    names = student_names(students, roster)
    errors = errors_from_mapping(
        {"preset": preset}, Parameter("preset"), label=lambda key: named("preset")
    )
    heading_step_deg = checks.number(
        heading_step_deg, Parameter("heading_step_deg"), None, "deg", -360.0, 360.0
    )
    if duration_s is not None:
        duration_s = checks.number(
            duration_s, Parameter("duration_s"), None, "s", 0.01, MAX_FLIGHT_S
        )
    flights = _flights(source, names, heading_step_deg, duration_s)
    table = []
    for k, (student, (run, heading, _)) in enumerate(zip(names, flights), start=1):
        variant = f"v{k:02d}"
        table.append(
            {
                "student": student,
                "variant": variant,
                "handout": f"{HANDOUTS_DIR}/{variant}",
                "run": f"{RUNS_DIR}/{run}",
                "imu": runs.corrupted_name(variant),
                "seed": variant_seed(seed, k),
                "preset": preset,
                "heading_deg": "" if heading is None else f"{heading:g}",
            }
        )
    settings = {
        "source": str(source),
        "students": len(names),
        "preset": preset,
        "seed": seed,
        "heading_step_deg": heading_step_deg,
        "duration_s": duration_s,
        "versions": runs.versions(),
    }
    planned = _planned(table)
    inputs = [Path(source) / n for n in runs.RUN_FILES] if isinstance(flights[0][2], Path) else []
    inputs += [] if roster is None else [Path(roster)]
    with outputs.folder(
        out, "class", force=force, inputs=inputs, earlier=is_class_dir, planned=planned
    ) as (tmp, written):
        key = tmp / KEY_DIR
        made = {}
        for row, (run, heading, how) in zip(table, flights):
            if run not in made:
                _write_flight_run(key / RUNS_DIR / run, how, heading, duration_s)
                made[run] = []
            made[run].append((row["variant"], row["seed"]))
        for run, variants in made.items():
            _add_variants(key / RUNS_DIR / run, variants, errors, preset)
        files = {
            key / ROSTER_NAME: roster_bytes(table),
            key / CLASS_JSON: tables.json_bytes(settings),
            tmp / "README.txt": CLASS_README.format(n=len(names), source=source, folder=out).encode(
                "utf-8"
            ),
        }
        for row in table:
            handout = handout_files(key / row["run"], row["imu"], variant=row["variant"])
            for name in HANDOUT_FILES:
                files[tmp / row["handout"] / name] = handout[name]
        atomic.write_files(files)
    header = ["student", "variant", "hand-out", "log", "seed", "heading, deg"]
    rows = [
        [r["student"], r["variant"], r["handout"], f"{r['run']}/{r['imu']}", str(r["seed"])]
        + [r["heading_deg"] or "-"]
        for r in table
    ]
    from ins_sim.report.text import text_table

    said = [f"a class of {len(names)} from {source}, sensor errors {preset}, seed {seed}:"]
    return said + text_table(header, rows, left_columns=4), written.kept


def _planned(table):
    """The files a class of the roster rows ``table`` writes (relative paths, module
    docstring), known before its flights are flown."""
    names = ["README.txt", f"{KEY_DIR}/{ROSTER_NAME}", f"{KEY_DIR}/{CLASS_JSON}"]
    for row in table:
        folder = f"{KEY_DIR}/{row['run']}"
        names += [f"{folder}/{n}" for n in (*runs.RUN_FILES, row["imu"])]
        names += [f"{row['handout']}/{n}" for n in HANDOUT_FILES]
    return sorted(set(names))


def roster_bytes(table):
    """roster.csv of the class's rows (csv quoting: names may hold commas; a cell a
    spreadsheet would take for a formula is neutralised, tables.spreadsheet_cell)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=ROSTER_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows({k: tables.spreadsheet_cell(v) for k, v in row.items()} for row in table)
    return buffer.getvalue().encode("utf-8")


@dataclass(frozen=True)
class ClassKey:
    """A class folder's key: its folder and the roster's rows (dicts of ROSTER_COLUMNS)."""

    folder: Path
    rows: tuple


def load_class(folder):
    """The key of a class folder; InputError naming key/roster.csv when it is not one."""
    folder = Path(folder)
    path = folder / KEY_DIR / ROSTER_NAME
    if not path.is_file():
        raise InputError(folder, f"no {KEY_DIR}/{ROSTER_NAME}: not a class folder")
    check_lines(path)
    reader = csv.DictReader(io.StringIO(read_settings_text(path)))
    if tuple(reader.fieldnames or ()) != ROSTER_COLUMNS:
        raise InputError(path, f"expected the columns {', '.join(ROSTER_COLUMNS)}")
    rows = []
    for number, row in enumerate(reader, start=2):
        if None in row or any(v is None for v in row.values()):
            raise InputError(f"{path}:{number}", f"expected {len(ROSTER_COLUMNS)} columns")
        row = {k: tables.from_spreadsheet_cell(v) for k, v in row.items()}
        checks.check_name(row["variant"], f"{path}:{number}", "variant")
        rows.append(row)
    if not rows:
        raise InputError(path, "holds no students")
    return ClassKey(folder, tuple(rows))


def class_settings(folder):
    """key/class.json of a class folder ({} when missing)."""
    path = Path(folder) / KEY_DIR / CLASS_JSON
    return tables.read_json(path) if path.is_file() else {}
