"""How often a filter's errors lie inside its own bounds: the share of time each error of
errors.csv (navigation minus truth) lies within K_SIGMA times the sigma the filter reports
for it, and the outages of the GNSS fixes the report marks.

For a consistent filter with Gaussian errors |e| <= 3 sigma holds 99.73 % of the time; a share
well below that says the filter is too confident. The errors are compared at the times of the
filter's sigma grid (filter.csv's rows) that are navigation samples, where the sigma holds as
written (no interpolation between the grid's points, across which a fix may have shrunk it).
"""

import numpy as np

from ins_sim.files.tables import time_keys

K_SIGMA = 3.0
SIGMA_OF = {
    "north_m": "sigma_north_m",
    "east_m": "sigma_east_m",
    "up_m": "sigma_up_m",
    "v_east_mps": "sigma_v_east_mps",
    "v_north_mps": "sigma_v_north_mps",
    "v_up_mps": "sigma_v_up_mps",
    "psi_arcmin": "sigma_psi_arcmin",
    "theta_arcmin": "sigma_theta_arcmin",
    "gamma_arcmin": "sigma_gamma_arcmin",
}
"""The errors of errors.csv (scoring.nav_errors.ERROR_COLUMNS) and their sigma columns of
filter.csv, same units."""
LOW_SHARE = 0.9
"""A share inside K_SIGMA sigma below this says the filter is more confident than its errors
(for Gaussian errors and a consistent filter the share is 0.9973; 0.9 leaves room for the
correlation of a short run's errors in time)."""
OUTAGE_FACTOR = 2.0
"""A gap between fixes longer than this many fix intervals (their median) is an outage."""


def at_grid(errors, sigma):
    """(error rows, sigma rows): positions in ``errors`` and ``sigma`` (DataFrames with t_s)
    of their common times, matched to 0.1 ms; of a time the grid holds twice (before and
    after an update) the last row."""
    keys_e = time_keys(errors["t_s"].to_numpy())
    keys_s = time_keys(sigma["t_s"].to_numpy())
    last = np.r_[keys_s[1:] != keys_s[:-1], True] if len(keys_s) else np.zeros(0, bool)
    rows_s = np.flatnonzero(last)
    _, i_e, i_s = np.intersect1d(keys_e, keys_s[rows_s], return_indices=True)
    return i_e, rows_s[i_s]


def inside_shares(errors, sigma, k=K_SIGMA):
    """{error column: share of the common times (at_grid) at which |error| <= k sigma}, for
    the columns of SIGMA_OF present in both; None for a column without a common time."""
    i_e, i_s = at_grid(errors, sigma)
    shares = {}
    for column, sigma_column in SIGMA_OF.items():
        if column not in errors.columns or sigma_column not in sigma.columns:
            continue
        if not len(i_e):
            shares[column] = None
            continue
        e = np.abs(errors[column].to_numpy(dtype=float)[i_e])
        s = sigma[sigma_column].to_numpy(dtype=float)[i_s]
        shares[column] = float(np.mean(e <= k * s))
    return shares


def outages(fix_t_s, factor=OUTAGE_FACTOR):
    """[(start_s, end_s)] of the gaps between consecutive fix times (s) longer than ``factor``
    times their median interval: from the last fix before to the first after."""
    t = np.asarray(fix_t_s, dtype=float)
    if len(t) < 3:
        return []
    steps = np.diff(t)
    long = np.flatnonzero(steps > factor * np.median(steps))
    return [(float(t[i]), float(t[i + 1])) for i in long]
