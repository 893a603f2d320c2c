"""Is this truth the truth of this log? Checks made before anything is scored, so that one
flight's log is never scored against another flight's truth (docs/algorithms.md, "Checking
truth against the log").

1. The truth's first row is run.json's start point, its first time the end of run.json's
   settling (a flight's), and the log's first time.
2. No shift of whole samples: the specific force the truth implies,
       f = dV/dt - g - hat(Omega_x + 2 u_x) V          (eq. 3.14 solved for L^T f_z)
   in geographic axes over each interval, is compared with the log's, L^T f_z with the
   truth's attitude (eq. 2.2), at lags of -MAX_LAG..MAX_LAG samples. Both are centred, so
   that a sensor bias or another gravity model does not matter. If another lag fits far
   better than 0 (its mean squared difference below SHIFT_RATIO of lag 0's), the truth is
   that many samples off the log. At rest, or whenever nothing moves, every lag fits alike
   and nothing is claimed.
"""

import numpy as np

from ins_sim.exceptions import InputError
from ins_sim.files.tables import time_keys
from ins_sim.nav.attitude import frame_matrices
from ins_sim.nav.config import Gravity
from ins_sim.nav.earth import earth_rate_enu_radps, gravity_rows_enu_mps2, transport_rate_enu_radps

START_TOLERANCE_DEG = 1e-8
"""run.json's start is the truth's first row, written with 10 decimals of a degree."""
START_TOLERANCE_M = 1e-3
MAX_LAG = 5
SHIFT_RATIO = 0.25


def check_start(truth, settings, truth_path, settings_path):
    """InputError if the truth's first row is not run.json's start point."""
    start = settings.get("start")
    if not isinstance(start, dict):
        return
    first = truth.iloc[0]
    off = [
        abs(float(first[key]) - float(start[key])) > tolerance
        for key, tolerance in (
            ("lat_deg", START_TOLERANCE_DEG),
            ("lon_deg", START_TOLERANCE_DEG),
            ("alt_m", START_TOLERANCE_M),
        )
        if isinstance(start.get(key), (int, float))
    ]
    if any(off):
        raise InputError(
            truth_path,
            f"starts at lat {first['lat_deg']:.7f} deg, lon {first['lon_deg']:.7f} deg, alt "
            f"{first['alt_m']:.3f} m, not at the start of {settings_path}: they are not of one "
            "flight",
        )


def implied_force_enu_mps2(truth):
    """The specific force (n-1, 3) the truth implies over each of its n-1 intervals, in
    geographic axes, m/s^2 (eq. 3.14 solved for L^T f_z, terms at the interval's start)."""
    t = truth["t_s"].to_numpy(dtype=np.float64)
    lat = np.radians(truth["lat_deg"].to_numpy(dtype=np.float64))
    alt = truth["alt_m"].to_numpy(dtype=np.float64)
    v = truth[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy(dtype=np.float64)
    rate = transport_rate_enu_radps(lat, alt, v) + 2.0 * earth_rate_enu_radps(lat)
    g = gravity_rows_enu_mps2(Gravity.JSBSIM, lat, alt)
    dv = np.diff(v, axis=0) / np.diff(t)[:, None]
    return dv - g[:-1] - np.cross(v, rate)[:-1]


CHUNK_ROWS = 1 << 16
"""Samples turned into forces at a time: the attitude matrices of a long log are never all
held at once."""


def _forces(truth, log, n):
    """(measured, implied) specific forces (n, 3) of the log's first n samples, in geographic
    axes: the log's turned by the truth's attitude, and the truth's own. Each sample's forces
    are computed once, CHUNK_ROWS samples at a time."""
    measured, implied = np.empty((n, 3)), np.empty((n, 3))
    for start in range(0, n, CHUNK_ROWS):
        rows = slice(start, min(start + CHUNK_ROWS, n))
        part = truth.iloc[rows.start : rows.stop + 1]
        L = frame_matrices(part.iloc[:-1])
        np.einsum("nij,ni->nj", L, log.f_mps2[rows], out=measured[rows])
        implied[rows] = implied_force_enu_mps2(part)
    return measured, implied


def shift_samples(truth, log):
    """The lag (in samples) by which the truth's rows fit the log best, 0 when lag 0 fits or
    nothing tells them apart. truth: rows at the log's sample times (the same length).
    Means are removed, then the squared misfits at every lag summed CHUNK_ROWS at a time."""
    n = min(len(truth), len(log)) - 1
    if n < 4 * MAX_LAG:
        return 0
    lags = np.arange(-MAX_LAG, MAX_LAG + 1)
    measured, implied = _forces(truth, log, n)
    sums = [np.zeros(3), np.zeros(3)]
    for start in range(0, n, CHUNK_ROWS):
        for k, f in enumerate((measured, implied)):
            sums[k] += f[start : start + CHUNK_ROWS].sum(axis=0)
    measured -= sums[0] / n
    implied -= sums[1] / n
    misfit = np.zeros(len(lags))
    count = 0
    for start in range(MAX_LAG, n - MAX_LAG, CHUNK_ROWS):
        stop = min(start + CHUNK_ROWS, n - MAX_LAG)
        for j, k in enumerate(lags):
            misfit[j] += np.sum((measured[start:stop] - implied[start + k : stop + k]) ** 2)
        count += stop - start
    misfit /= max(count, 1)
    best = int(np.argmin(misfit))
    at_zero = misfit[MAX_LAG]
    return int(lags[best]) if lags[best] != 0 and misfit[best] < SHIFT_RATIO * at_zero else 0


def check_truth(truth, log, settings, truth_path, settings_path):
    """InputError naming the truth file if it is not the truth of ``log`` (an ImuLog): another
    start point than run.json's, another first time than the log's, or rows shifted by whole
    samples against the log."""
    check_start(truth, settings, truth_path, settings_path)
    settle_s = settings.get("settle_s")
    if isinstance(settle_s, (int, float)) and time_keys(truth["t_s"].iloc[0]) != time_keys(
        settle_s
    ):
        raise InputError(
            truth_path,
            f"starts at t = {truth['t_s'].iloc[0]:.4f} s, not at the end of the settling, "
            f"{settle_s:g} s, that {settings_path} records: they are not of one flight",
        )
    if time_keys(truth["t_s"].iloc[0]) != time_keys(log.t_s[0]):
        raise InputError(
            truth_path,
            f"starts at t = {truth['t_s'].iloc[0]:.4f} s and the log at t = {log.t_s[0]:.4f} s: "
            "they are not of one recording",
        )
    keys = time_keys(truth["t_s"].to_numpy())
    n = int(np.searchsorted(keys, time_keys(log.t_s[-1]), side="right"))
    if n == len(log) and np.array_equal(keys[:n], time_keys(log.t_s)):
        lag = shift_samples(truth.iloc[:n], log)
        if lag:
            samples = f"{abs(lag)} sample{'s' * (abs(lag) > 1)} {'late' if lag < 0 else 'early'}"
            raise InputError(
                truth_path,
                f"is {samples} against the log (its accelerations fit the log's specific force "
                "best there): the truth and the log are not of one recording",
            )
