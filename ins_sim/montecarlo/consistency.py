"""The aided Monte Carlo's consistency (``consistency.csv``): at each grid time, the averaged
NEES of the filter's position, velocity and attitude errors over the N realizations and the
averaged NIS of the GNSS updates since the previous grid time, each with its chi^2 band of
probability analysis.consistency.PROBABILITY (Bar-Shalom, Li and Kirubarajan 2001, section
5.4), and the share of the times each lies inside (summary.json). summary.json also gets the
whitened GNSS innovations' autocorrelation at the lags of realization.LAGS, pooled over the
runs, the updates and their components (whiteness): r_l = sum w_k . w_(k+l) over sum
w_k . w_k, the sample autocorrelation of a series of zero mean (Box and Jenkins, Time Series
Analysis, 1976, chapter 2), with its 95 % bound 1.96/sqrt(D) for white innovations, D the
degrees of freedom of all the updates of all the runs (Bar-Shalom et al., section 5.4).

Columns: t_s (the filter's covariance point, s), nav_time_s; nees_position, nees_velocity,
nees_attitude (each of 3 degrees of freedom, so one band nees_low, nees_high: chi^2(3 N) over
N); nis_gnss, the mean over the runs and over the C updates of the interval, of D degrees of
freedom in all, and its band nis_low, nis_high (chi^2(D) over C); nis_updates, C / N. Rows
without an update leave the NIS columns empty and out of its share. Sums run over the
realizations in the order of their numbers: the bytes do not depend on the cluster.
"""

from dataclasses import fields

import numpy as np
import pandas as pd

from ins_sim.analysis.consistency import PROBABILITY, averaged_band, share_inside
from ins_sim.montecarlo.realization import CONSISTENCY, LAGS
from ins_sim.sensors.error_model import SIGNED

NEES = ("nees_position", "nees_velocity", "nees_attitude")
DECIMALS = 4
"""Digits after the point of the NEES and NIS columns."""


def table(extra, nav_t0_s):
    """consistency.csv as a DataFrame from every realization's CONSISTENCY columns, extra
    (N, G, len(CONSISTENCY)), the navigation starting at nav_t0_s (s)."""
    n_runs = extra.shape[0]
    column = {name: extra[:, :, k] for k, name in enumerate(CONSISTENCY)}
    t_s = column["t_cov_s"][0]
    out = {"t_s": t_s, "nav_time_s": t_s - nav_t0_s}
    for name in NEES:
        out[name] = column[name].mean(axis=0)
    low, high = averaged_band(n_runs, 3)
    out["nees_low"] = np.full(len(t_s), low)
    out["nees_high"] = np.full(len(t_s), high)
    count = column["nis_count"].sum(axis=0)
    dof = column["nis_dof"].sum(axis=0)
    some = count > 0
    nis = np.full(len(t_s), np.nan)
    nis_low, nis_high = np.full(len(t_s), np.nan), np.full(len(t_s), np.nan)
    nis[some] = column["nis_sum"].sum(axis=0)[some] / count[some]
    for g in np.flatnonzero(some):
        band = averaged_band(1, int(round(dof[g])))
        nis_low[g], nis_high[g] = band[0] / count[g], band[1] / count[g]
    out["nis_gnss"], out["nis_low"], out["nis_high"] = nis, nis_low, nis_high
    out["nis_updates"] = count / n_runs
    return pd.DataFrame(out)


def whiteness(extra):
    """{lags, autocorrelation, bound} of every realization's CONSISTENCY columns, extra
    (N, G, len(CONSISTENCY)), summed in the order of the realizations' numbers: the
    estimator of analysis.consistency.autocorrelation from the runs' sums; None without an
    update."""
    column = {name: extra[:, :, k] for k, name in enumerate(CONSISTENCY)}
    squares = float(column["white_sq"].sum())
    dof = float(column["nis_dof"].sum())
    if dof == 0.0 or squares == 0.0:
        return None
    rho = [float(column[f"white_lag_{lag}"].sum()) / squares for lag in LAGS]
    return {"lags": list(LAGS), "autocorrelation": rho, "bound": 1.96 / float(np.sqrt(dof))}


def decimals():
    """Digits after the point of each column of table's."""
    names = (*NEES, "nees_low", "nees_high", "nis_gnss", "nis_low", "nis_high", "nis_updates")
    return dict.fromkeys(names, DECIMALS)


def shares(frame):
    """{column: the share of its times inside its band} of table's frame, as written."""
    a = {name: frame[name].to_numpy(dtype=np.float64) for name in frame.columns}
    out = {name: share_inside(a[name], (a["nees_low"], a["nees_high"])) for name in NEES}
    some = np.isfinite(a["nis_gnss"])
    band = (a["nis_low"][some], a["nis_high"][some])
    out["nis_gnss"] = share_inside(a["nis_gnss"][some], band) if some.any() else None
    return out


def summary_of(frame, n_runs, errors, white):
    """summary.json's consistency entry; ``errors`` the SensorErrors of the realizations,
    whose nonzero error_model.SIGNED settings it names, in the settings' order: every run
    applies them as they are, so the runs share an error and the averaged NEES is not the
    chi^2 test (docs/filter.md); ``white`` whiteness's entry (None without an update)."""
    return {
        "probability": PROBABILITY,
        "runs": n_runs,
        "nees_band": [float(frame["nees_low"].iloc[0]), float(frame["nees_high"].iloc[0])],
        "share_inside": shares(frame),
        "whiteness": white,
        "same_in_every_run": [
            f.name for f in fields(errors) if f.name in SIGNED and np.any(getattr(errors, f.name))
        ],
    }


def lines(entry):
    """What the command prints of summary_of's entry."""
    p = round(100 * entry["probability"])
    low, high = entry["nees_band"]
    out = [
        f"consistency over {entry['runs']} runs, share of the times inside the chi^2 {p} % "
        f"band (consistency.csv):"
    ]
    for name, share in entry["share_inside"].items():
        band = f" [{low:.3f}, {high:.3f}]" if name in NEES else ""
        shown = "no update" if share is None else f"{100 * share:.1f} %"
        out.append(f"  averaged {name.replace('_', ' ')}{band}: {shown}")
    white = entry.get("whiteness")
    if white is not None:
        rho, bound = np.abs(white["autocorrelation"]), white["bound"]
        lags = white["lags"]
        out.append(
            f"  innovations' autocorrelation at lags {lags[0]}-{lags[-1]}: largest "
            f"{rho.max():.4f} against the 95 % bound {bound:.4f}, {int(np.sum(rho > bound))} of "
            f"{len(lags)} outside"
        )
    if entry["same_in_every_run"]:
        out.append(
            f"note: {', '.join(entry['same_in_every_run'])} are the same in every run (settings, "
            "not draws), which the filter takes as one sigma each: the runs share their error, "
            "so the NEES shares are not the chi^2 test (docs/filter.md, 'Consistency and its "
            "tests')"
        )
    return out
