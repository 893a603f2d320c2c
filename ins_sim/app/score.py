"""``score``: any trajectory scored against a run's truth as ``navigate`` scores its own
(scoring.nav_errors): the errors at common sample times and their summary."""

from pathlib import Path

import pandas as pd

from ins_sim.app.outcome import Outcome
from ins_sim.files import runs, tables
from ins_sim.nav.navigator import Navigation
from ins_sim.report import text
from ins_sim.scoring import nav_errors


def score(run, nav):
    """Score a navigation against a run's truth.

    Parameters
    ----------
    run : str or Path
        A run directory holding truth.csv.
    nav : app.navigate.NavigationResult, nav.navigator.Navigation, DataFrame, str or Path
        The navigation: a result of ``navigate``, a table of tables.NAV_COLUMNS (t_s a
        column or the index), or a navigation CSV such as nav.csv.

    Returns
    -------
    scoring.nav_errors.Scored
        Rows at common times, errors (nav_errors.ERROR_COLUMNS) and the summary.
    """
    truth_path = Path(run) / runs.TRUTH_NAME
    truth = tables.read_csv(truth_path)
    navigation = getattr(nav, "navigation", nav)
    if isinstance(navigation, Navigation):
        nav = navigation.frame
    elif isinstance(nav, (str, Path)):
        nav = tables.read_csv(nav)
    elif isinstance(nav, pd.DataFrame) and "t_s" not in nav.columns:
        nav = nav.reset_index()
    return nav_errors.score(truth, nav, truth_path)


def run(run_dir, nav_path):
    """The ``score`` command: the summary table of the navigation CSV ``nav_path`` against the
    truth of ``run_dir``; nothing is written."""
    scored = score(run_dir, nav_path)
    return Outcome(
        [
            f"{nav_path} against {Path(run_dir) / runs.TRUTH_NAME}:",
            *text.format_summary(scored.summary),
        ]
    )
