"""``grade``: a student's trajectory graded against the flight (RUN TRAJECTORY,
practicum.grade), or a class's submissions graded into one table (CLASS SUBMISSIONS,
practicum.class_grades)."""

from pathlib import Path

from ins_sim.app.outcome import Outcome, kept_lines, wrote_line
from ins_sim.exceptions import InputError, Parameter
from ins_sim.practicum import class_grades, classroom, grade


def is_class(folder):
    """True for a class folder (its key holds the roster)."""
    return (Path(folder) / classroom.KEY_DIR / classroom.ROSTER_NAME).is_file()


def run(first, second, *, imu=None, criteria=None, out=None, force=False):
    """Grade the trajectory file ``second`` against the run ``first`` (the log ``imu``
    the student was given), or, when ``first`` is a class folder, the folder of submissions
    ``second``; with the criteria file ``criteria`` (default: the packaged one) into
    ``out`` (files.outputs: what else the folder holds is kept); an earlier grade is
    replaced only with ``force``."""
    if is_class(first):
        if imu is not None:
            raise InputError(Parameter("imu"), "a class's roster names each student's log")
        lines, written, kept = class_grades.grade_class(
            first, second, criteria=criteria, out=out, force=force
        )
    else:
        _, lines, written, kept = grade.grade_files(
            first, second, imu=imu, criteria=criteria, out=out, force=force
        )
    folder = written[0].parent
    return Outcome([*lines, wrote_line(written), *kept_lines(folder, kept)], written)
