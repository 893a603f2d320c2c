"""The statistics of the realizations on the grid (``stats.csv``), their values at the end and
at the summary's marks (``summary.json``), and the table of each realization (``runs.parquet``).

For every error E of errors.csv: E_mean and E_std (sample standard deviation, ddof = 1) of the
signed error; E_p50, E_p95, E_p99 the percentiles of its magnitude |E| (numpy's linear
interpolation), so that "95 % of the runs stay within E_p95" reads off the table. Where the
covariance model gives E (covariance.OUTPUTS): E_mean_model, the navigator's error on the ideal
log plus the model's mean from the fixed sensor terms, and E_std_model. All sums run over the
realizations in the order of their numbers, so the bytes do not depend on the cluster.
"""

import io

import numpy as np
import pandas as pd

from ins_sim.analysis.covariance import OUTPUTS
from ins_sim.montecarlo.realization import DRAWN_COLUMNS, ERRORS
from ins_sim.report.text import formatter
from ins_sim.scoring.nav_errors import ERROR_DECIMALS, MARKS_S, mark_indices

PERCENTILES = (50, 95, 99)
KINDS = ("mean", "std") + tuple(f"p{p}" for p in PERCENTILES)
MODEL_KINDS = ("mean_model", "std_model")
RATIO_DECIMALS = 4


def decimals():
    """Digits after the point of each column: those of errors.csv for its error."""
    return {
        f"{name}_{kind}": ERROR_DECIMALS[name] for name in ERRORS for kind in KINDS + MODEL_KINDS
    }


def statistics(series, t_s, nav_time_s, ideal, model):
    """stats.csv as a DataFrame.

    Parameters
    ----------
    series : (N, G, len(ERRORS)) array
        Every realization's errors on the grid.
    t_s, nav_time_s : (G,) arrays
        The grid's sample times and navigation times, s.
    ideal : (G, len(ERRORS)) array
        The errors of the ideal log's navigation.
    model : covariance.Model or None
        The model's mean and standard deviation of OUTPUTS on the grid (None: no model
        columns, as for the aided Monte Carlo; ``ideal`` is then unused).
    """
    magnitude = np.abs(series)
    quantiles = np.percentile(magnitude, PERCENTILES, axis=0)
    table = {"t_s": t_s, "nav_time_s": nav_time_s}
    for e, name in enumerate(ERRORS):
        table[f"{name}_mean"] = series[:, :, e].mean(axis=0)
        table[f"{name}_std"] = series[:, :, e].std(axis=0, ddof=1)
        for q, p in enumerate(PERCENTILES):
            table[f"{name}_p{p}"] = quantiles[q, :, e]
        if name in OUTPUTS and model is not None:
            o = OUTPUTS.index(name)
            table[f"{name}_mean_model"] = ideal[:, e] + model.mean[:, o]
            table[f"{name}_std_model"] = model.std[:, o]
    return pd.DataFrame(table)


def summary_of(stats):
    """{"marks_s": [...], "errors": {E: {kind: [value at each mark and the end]}}}: the
    statistics at the navigation times of nav_errors.MARKS_S the run reaches, then at its end."""
    nav_time_s = stats["nav_time_s"].to_numpy()
    rows = list(mark_indices(nav_time_s, MARKS_S).items())
    rows.append((float(nav_time_s[-1]), len(nav_time_s) - 1))
    errors = {}
    for name in ERRORS:
        modelled = f"{name}_std_model" in stats
        kinds = KINDS + (MODEL_KINDS if modelled else ())
        entry = {kind: [float(stats[f"{name}_{kind}"].iloc[i]) for _, i in rows] for kind in kinds}
        if modelled:
            entry["std_ratio"] = [
                round(s / m, RATIO_DECIMALS) if m > 0.0 else None
                for s, m in zip(entry["std"], entry["std_model"])
            ]
        errors[name] = entry
    return {"at_nav_time_s": [float(t) for t, _ in rows], "errors": errors}


def runs_table(series, drawn):
    """runs.parquet's table: the realization's number, its errors at the end (end_E) and its
    once-per-run draws (DRAWN_COLUMNS)."""
    table = {"run": np.arange(len(series), dtype=np.int64)}
    for e, name in enumerate(ERRORS):
        table[f"end_{name}"] = series[:, -1, e]
    for d, name in enumerate(DRAWN_COLUMNS):
        table[name] = drawn[:, d]
    return pd.DataFrame(table)


def parquet_bytes(frame):
    """A DataFrame as Parquet (pyarrow), bytes."""
    buffer = io.BytesIO()
    frame.to_parquet(buffer, engine="pyarrow", index=False)
    return buffer.getvalue()


UNITS = {
    "m": ("north_m", "east_m", "up_m", "horizontal_m"),
    "m/s": ("v_east_mps", "v_north_mps", "v_up_mps", "velocity_mps"),
    "arcmin": ("psi_arcmin", "theta_arcmin", "gamma_arcmin"),
}


def unit_of(name):
    return next(unit for unit, names in UNITS.items() if name in names)


RATIO_DECIMALS = 3
"""Decimals of the std/model ratio (dimensionless)."""
END_COLUMNS = ("mean", "std", "std_model", "std_ratio", "p95", "p99")
"""The end table's statistics after the name and unit; all but the ratio in the row's unit."""


def end_rows(summary):
    """Rows of the table at the end of navigation: the statistics and the model, each row's
    numbers of its unit in one format (report.text.formatter), the ratio with RATIO_DECIMALS;
    "none" where a value is not finite, "" where the model has none."""
    rows = []
    for name in ERRORS:
        entry = summary["errors"][name]
        last = {k: entry[k][-1] for k in END_COLUMNS if k in entry}
        last = {k: v if v is not None and np.isfinite(v) else None for k, v in last.items()}
        show = formatter([v for k, v in last.items() if k != "std_ratio" and v is not None])
        cells = []
        for key in END_COLUMNS:
            if key not in last:
                cells.append("")
            elif last[key] is None:
                cells.append("none")
            elif key == "std_ratio":
                cells.append(f"{last[key]:.{RATIO_DECIMALS}f}")
            else:
                cells.append(show(last[key]))
        rows.append([name, unit_of(name), *cells])
    return rows
