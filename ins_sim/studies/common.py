"""What the studies share: their defaults, the times they report, how they thin a curve for
a figure, and how a study is written (NAME.csv, NAME.png and NAME.md in one folder)."""

from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ins_sim.exceptions import InputError
from ins_sim.files import atomic, runs
from ins_sim.inputs import run as run_input
from ins_sim.report.plots import png_bytes

ALIGN_S = 180.0
"""The manual's alignment time, three minutes (section 4.1)."""
LAT_DEG = 55.7
"""Latitude of the studies at rest: Moscow, where the manual's practicum is flown."""
DURATION_S = 3600.0
"""Navigation time of the studies of long-term errors: an hour, most of a Schuler period."""
REPORT_MIN = (5, 10, 20, 30, 40, 50, 60)
"""Navigation times (min) at which the studies' tables quote their curves."""
CURVE_POINTS = 2000
"""Points per curve in a study's figure at most."""
FIGURE_DPI = 110


@dataclass(frozen=True)
class StudyResult:
    """A study's outcome: its table, figure, and markdown text (derivation and findings);
    ``markdown`` names the figure as NAME.png."""

    name: str
    table: pd.DataFrame
    figure: Figure
    markdown: str


def flight_input(run_dir, study):
    """The resolved run (inputs.run.NavigateInput) a flight study works on; InputError unless
    ``run_dir`` is a run directory with truth.csv (the truth its comparisons need)."""
    if run_dir is None:
        raise InputError(
            f"study {study}", "give a run directory with truth.csv, e.g. runs/cruise-1h"
        )
    inp = run_input.resolve(run_dir)
    if inp.truth_path is None:
        raise InputError(run_dir, f"the {study} study needs {runs.TRUTH_NAME} in the run directory")
    return inp


def sample_at(t_s, time_s):
    """Index of the first sample of the increasing times t_s at or after time_s (the last if
    none)."""
    return int(min(np.searchsorted(t_s, time_s - 1e-6), len(t_s) - 1))


def report_samples(t_s, marks_min=REPORT_MIN):
    """[(minute, index)] of the report times the curve of times t_s (s) reaches (to 1 s)."""
    return [(m, sample_at(t_s, m * 60.0)) for m in marks_min if m * 60.0 <= t_s[-1] + 1.0]


def thin(n, points=CURVE_POINTS):
    """A slice keeping about ``points`` of n samples, evenly, for a figure."""
    return slice(None, None, max(1, n // points))


def markdown_table(table, floatfmt=".4g"):
    """A DataFrame as a GitHub markdown table."""
    cols = list(table.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in table.itertuples(index=False):
        cells = [format(v, floatfmt) if isinstance(v, float) else str(v) for v in row]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write(result, out_dir):
    """Write NAME.csv, NAME.png and NAME.md into ``out_dir`` (each atomically); return their
    paths."""
    csv_path = out_dir / f"{result.name}.csv"
    png_path = out_dir / f"{result.name}.png"
    md_path = out_dir / f"{result.name}.md"
    atomic.write_text(csv_path, result.table.to_csv(index=False, float_format="%.6g"))
    atomic.write_bytes(png_path, png_bytes(result.figure, dpi=FIGURE_DPI))
    atomic.write_text(md_path, result.markdown)
    return csv_path, png_path, md_path
