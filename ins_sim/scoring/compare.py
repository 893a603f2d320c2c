"""Several navigation results of one flight side by side (``python -m ins_sim compare``):
loading them with their truth, checking that they are of one flight, and scoring each as
``navigate`` does (nav_errors.score). The page and table are report.compare_page.

A result is a navigation CSV (``nav.csv``, ``nav-NAME.csv``) or a run directory (its
``nav.csv``). Its truth is the file its summary names (``summary.json`` or
``summary-NAME.json`` beside it, key ``truth_csv``), else ``truth.csv`` in its folder.
Results are of one flight when their truth tables hold the same rows (tables.NAV_COLUMNS,
exactly) and, where run.json lies beside the truth, the same scenario and start point; they
must also share sample times. Errors are recomputed from the navigation and the truth.
"""

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import runs, tables
from ins_sim.files.tables import time_keys
from ins_sim.nav.config import Init, NavigatorConfig
from ins_sim.scoring.nav_errors import score


@dataclass(frozen=True)
class Result:
    """One navigation result to compare, with the truth it refers to."""

    nav_path: Path
    truth_path: Path
    nav: pd.DataFrame
    truth: pd.DataFrame
    settings: dict
    navigation: dict
    config: NavigatorConfig | None = None
    """The navigator's settings its summary records (None for a result without them)."""


def load(path):
    """The Result of a navigation CSV or a run directory; InputError if it or its truth is
    missing, or if a result of navigate (nav.csv, nav-NAME.csv) is not whole
    (files.runs.check_result)."""
    path = Path(path)
    nav_path = runs.result_paths(path)["nav"] if path.is_dir() else path
    if not nav_path.is_file():
        raise InputError(
            nav_path, "no such navigation result; run navigate first or give a nav CSV"
        )
    if nav_path.name == runs.RESULT_FILES["nav"] or nav_path.name.startswith("nav-"):
        runs.check_result(nav_path)
    summary_file = runs.result_paths(nav_path.parent, runs.result_name_of(nav_path))["summary"]
    saved = tables.read_json(summary_file) if summary_file.is_file() else {}
    truth_name = saved.get("truth_csv")
    truth_path = (
        summary_file.parent / truth_name
        if isinstance(truth_name, str)
        else nav_path.parent / runs.TRUTH_NAME
    )
    if not truth_path.is_file():
        raise InputError(
            nav_path,
            f"no truth for it ({truth_path} is missing): compare scores results against their "
            "flight's truth",
        )
    navigation = saved.get("navigation") if isinstance(saved.get("navigation"), dict) else {}
    config = (
        NavigatorConfig.from_settings(navigation, summary_file) if "method" in navigation else None
    )
    return Result(
        nav_path=nav_path,
        truth_path=truth_path,
        nav=tables.read_csv(nav_path),
        truth=tables.read_csv(truth_path),
        settings=runs.read_settings(truth_path.parent),
        navigation=navigation,
        config=config,
    )


def _same_rows(a, b):
    columns = list(tables.NAV_COLUMNS)
    return a.shape[0] == b.shape[0] and np.array_equal(a[columns].to_numpy(), b[columns].to_numpy())


def check_same_flight(results):
    """InputError naming the first result that is not of the first one's flight, and why."""
    first = results[0]
    for other in results[1:]:
        where = f"{first.nav_path} and {other.nav_path}"
        for key in ("scenario", "start"):
            if (
                key in first.settings
                and key in other.settings
                and first.settings[key] != other.settings[key]
            ):
                raise InputError(
                    where,
                    f"results of different flights: {key} {first.settings[key]!r} against "
                    f"{other.settings[key]!r}; compare results of one flight only",
                )
        if not (
            os.path.samefile(first.truth_path, other.truth_path)
            or _same_rows(first.truth, other.truth)
        ):
            raise InputError(
                where,
                f"results of different flights: truth {first.truth_path} and {other.truth_path} "
                "differ; compare results of one flight only",
            )
        common = np.intersect1d(time_keys(first.nav["t_s"]), time_keys(other.nav["t_s"]))
        if len(common) == 0:
            raise InputError(
                where, "no common sample time: the results are on different time bases"
            )


def labels_of(results, labels=None):
    """Legend labels: the given ones, else each result's name, else its method and gravity
    model (and "from truth" for a truth start), else its file; repeated labels take the
    file's path."""
    if labels is not None:
        if len(labels) != len(results):
            raise InputError(
                Parameter("labels"),
                f"{len(labels)} labels for {len(results)} results; give one per result",
            )
        return list(labels)
    auto = []
    for r in results:
        if r.navigation.get("name"):
            auto.append(str(r.navigation["name"]))
        elif r.config is not None:
            start = ", from truth" if r.config.init == Init.TRUTH else ""
            auto.append(f"{r.config.method.label}, gravity {r.config.gravity.label}{start}")
        else:
            auto.append(str(r.nav_path))
    return [str(r.nav_path) if auto.count(a) > 1 else a for a, r in zip(auto, results)]


def score_all(results):
    """The nav_errors.Scored of each Result against its own truth."""
    return [score(r.truth, r.nav, r.truth_path) for r in results]
