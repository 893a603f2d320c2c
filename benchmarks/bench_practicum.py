"""Grading an hour's trajectory: a stationary run of 180 s of alignment and one hour of
navigation (378 000 samples at 100 Hz, made from the formulas), the package's own nav.csv as
the student's file of ten columns (360 001 rows, 44 MB); pinned to one core. Times the reader
(fast pass; target <= 2 s), the key (log, truth and the three reference navigations;
target <= 6 s), the grade (target <= 2 s) and the page (target <= 5 s), and the careful pass
alone for comparison; and the same file with one bad last line, refused: its time against the
valid file's read (target <= 1.5 times), and its peak traced memory, which the rows do not
grow: the refusal of a file of twice the rows against this one's (target <= 1.2 times; the
valid read's peak doubles). Prints the median of several runs."""

import os
import statistics
import tempfile
import time
import tracemalloc
from pathlib import Path

if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

from ins_sim import api
from ins_sim.exceptions import InputError
from ins_sim.flight.stationary import write_stationary_run
from ins_sim.practicum import grade, trajectory
from ins_sim.practicum.criteria import load_criteria

RUNS = 3


def median_s(work, runs=RUNS):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        work()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def peak_bytes(work):
    """Peak memory traced (numpy's arrays included) while ``work()`` runs."""
    tracemalloc.start()
    try:
        work()
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


def refused(path):
    def work():
        try:
            trajectory.read_trajectory(path)
        except InputError:
            return
        raise AssertionError("a bad last line was read")

    return work


def main():
    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "rest"
        write_stationary_run(run, 55.97, 37.41, 191.0, -30.0, 0.45, 0.0, 3780.0, 180.0)
        nav = api.navigate(run, out=tmp, write=True, report=False).written[0]
        size_mb = nav.stat().st_size / 1e6
        criteria = load_criteria()
        read_s = median_s(lambda: trajectory.read_trajectory(nav))
        careful_s = median_s(lambda: trajectory.careful(nav, 2), runs=1)
        key_s = median_s(lambda: grade.load_key(run))
        key = grade.load_key(run)
        student = trajectory.read_trajectory(nav)
        grade_s = median_s(lambda: grade.grade(key, student, criteria))
        result = grade.grade(key, student, criteria)
        page_s = median_s(lambda: grade.grade_bytes(key, result))
        data = nav.read_bytes()
        bad = Path(tmp) / "bad-last-line.csv"
        bad.write_bytes(data.rstrip(b"\n") + b"x\n")
        twice = Path(tmp) / "twice-bad-last-line.csv"
        twice.write_bytes(data + data.split(b"\n", 1)[1].rstrip(b"\n") + b"x\n")
        refuse_s = median_s(refused(bad))
        read_peak = peak_bytes(lambda: trajectory.read_trajectory(nav))
        refuse_peak = peak_bytes(refused(bad))
        twice_peak = peak_bytes(refused(twice))
    print(f"trajectory of {len(student.frame)} rows, {size_mb:.0f} MB, ten columns:")
    print(f"  read (fast pass)   {read_s:6.2f} s  (target <= 2 s)")
    print(f"  careful pass alone {careful_s:6.2f} s  (for comparison)")
    print(f"  key (log, truth, three reference navigations) {key_s:6.2f} s  (target <= 6 s)")
    print(f"  grade              {grade_s:6.2f} s  (target <= 2 s)")
    print(f"  grade.json + grade.html {page_s:6.2f} s  (target <= 5 s)")
    print(
        f"  a bad last line refused in {refuse_s:6.2f} s = {refuse_s / read_s:.2f} x the read "
        "(target <= 1.5)"
    )
    print(
        f"  its peak memory {refuse_peak / 1e6:.0f} MB (the valid read's {read_peak / 1e6:.0f} "
        f"MB); with twice the rows {twice_peak / 1e6:.0f} MB = {twice_peak / refuse_peak:.2f} x "
        "(target <= 1.2)"
    )


if __name__ == "__main__":
    main()
