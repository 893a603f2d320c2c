"""One realization of a Monte Carlo run, in memory: corrupt the ideal log with the seed (S, k),
align and navigate it (nav.navigator.navigate), score it against truth (scoring.nav_errors)
and keep the errors on a coarse grid. The same function runs on every Dask worker.

Random draws of realization k of a campaign of seed S: the sensor errors draw from
numpy.random.SeedSequence((S, k)) exactly as corrupt_log does from any seed (its eight
spawned streams); the altimeter's white noise of the baro modes draws standard_normal(n) from
the ninth child, SeedSequence((S, k), spawn_key=(8,)); with GNSS (Campaign.aiding) the fixes
draw from the tenth, SeedSequence((S, k), spawn_key=(9,)), as flight.gnss.simulate draws from
any seed, and the matched filter (nav.aided.navigate_aided) navigates instead of the plain
navigator. Nothing depends on where or when the realization runs.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ins_sim.analysis.consistency import nees
from ins_sim.exceptions import InputError
from ins_sim.files.imu_log import ImuLog
from ins_sim.flight.gnss import simulate
from ins_sim.nav.aided import FilterSettings, navigate_aided
from ins_sim.nav.attitude import frame_matrices
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import radii_m
from ins_sim.nav.navigator import alignment_samples, navigate
from ins_sim.nav.start import StartPoint
from ins_sim.scoring.nav_errors import ERROR_COLUMNS, row_errors
from ins_sim.sensors.error_model import STREAMS, corrupt_log, drawn_terms, seed_sequence
from ins_sim.sensors.gnss import GnssSettings

ERRORS = ERROR_COLUMNS[2:]
"""The error columns a realization returns, those of errors.csv after t_s and nav_time_s."""
DRAWN = (
    "gyro_turn_on_bias_dph",
    "gyro_markov0_dph",
    "accel_turn_on_bias_mps2",
    "accel_markov0_mps2",
)
"""The once-per-run draws recorded for every realization (error_model.drawn_terms)."""
DRAWN_COLUMNS = tuple(
    f"{key.rpartition('_')[0]}_z{axis}_{key.rpartition('_')[2]}"
    for key in DRAWN
    for axis in (1, 2, 3)
)
ALTIMETER_CHILD = len(STREAMS)
"""spawn_key of the altimeter noise's SeedSequence, the child after the sensors' streams."""
GNSS_CHILD = ALTIMETER_CHILD + 1
"""spawn_key of the GNSS errors' SeedSequence, the child after the altimeter's."""
LAGS = tuple(range(1, 11))
"""The lags (in GNSS updates) of the innovations' autocorrelation."""
CONSISTENCY = ("t_cov_s", "nees_position", "nees_velocity", "nees_attitude", "nis_sum")
CONSISTENCY += ("nis_count", "nis_dof", "white_sq", *(f"white_lag_{lag}" for lag in LAGS))
"""The columns an aided realization appends to its errors on the grid: the time of the
filter's covariance point used at the grid row (the latest at or before it, s), the NEES of
the position, velocity and attitude errors there, the sum, number and total degrees of
freedom of the NIS of the GNSS updates since the previous grid row, and of those updates'
whitened innovations w_k (unit covariance for a consistent filter) the sum of w_k . w_k and,
for each lag l of LAGS, of w_k . w_(k+l) (the update l later, if it falls in the grid too)."""


@dataclass(frozen=True)
class Aiding:
    """What an aided Monte Carlo adds: the receiver whose errors each realization draws
    (sensors.gnss.GnssSettings), the filter's models (nav.aided.FilterSettings), the run's
    truth (truth.csv, for the fixes) and the truth at every log sample (for the NEES), and
    what the log's samples are (nav.precise.INCREMENTS)."""

    receiver: GnssSettings
    settings: FilterSettings
    truth: pd.DataFrame
    truth_samples: pd.DataFrame
    increments: str = "integrating"


@dataclass(frozen=True)
class Campaign:
    """What every realization of a Monte Carlo shares, sent to the workers once.

    log: the ideal ImuLog; start, rate_hz: the navigator's start point (deg, deg, m) and the
    log's rate (Hz); config: the navigator's settings (nav.config.NavigatorConfig, its align_s
    set; the white noise of its altimeter is drawn per realization); altimeter_m: for the baro
    modes, the altimeter's heights without noise at every log sample (truth plus bias, m),
    else None; grid: rows of the navigation (0 = the first sample after the alignment) kept
    for the statistics; truth_rows: truth at those rows.
    """

    log: ImuLog
    start: StartPoint
    rate_hz: float
    config: NavigatorConfig
    altimeter_m: np.ndarray | None
    grid: np.ndarray
    truth_rows: pd.DataFrame
    where: str = "IMU log"
    aiding: Aiding | None = None

    @property
    def t0_s(self):
        """Time of the first navigation sample, s."""
        return float(self.log.t_s[alignment_samples(self.config.align_s, self.rate_hz)])


def altimeter_heights(campaign, seed):
    """The altimeter of realization ``seed`` ((S, k)): campaign.altimeter_m plus its white
    noise, or None for the free channel."""
    if campaign.altimeter_m is None:
        return None
    noise_m = campaign.config.altimeter.noise_m
    if noise_m == 0.0:
        return campaign.altimeter_m
    sequence = seed_sequence(seed, campaign.where)
    child = np.random.SeedSequence(sequence.entropy, spawn_key=(ALTIMETER_CHILD,))
    rng = np.random.Generator(np.random.PCG64(child))
    return campaign.altimeter_m + noise_m * rng.standard_normal(len(campaign.altimeter_m))


def navigate_errors(campaign, log, altimeter_m=None):
    """Errors (len(grid), len(ERRORS)) of the navigation of ``log`` at the grid rows."""
    nav = navigate(
        log,
        campaign.start,
        campaign.config,
        rate_hz=campaign.rate_hz,
        where=campaign.where,
        altimeter_m=altimeter_m,
    ).frame
    rows = nav.iloc[campaign.grid].reset_index(drop=True)
    err = row_errors(campaign.truth_rows, rows, campaign.t0_s)
    return err[list(ERRORS)].to_numpy(dtype=np.float64)


def filter_errors(nav_rows, truth_rows):
    """(K, 9) errors of matched rows in the filter's error state (docs/filter.md): position
    East, North, Up (m), velocity East, North, Up (m/s), and the attitude error phi (rad)
    with L_nav = L (E + [phi x]), L the truth's attitude matrix (eq. 2.2); small angles."""
    lat = np.radians(truth_rows["lat_deg"].to_numpy(dtype=np.float64))
    alt = truth_rows["alt_m"].to_numpy(dtype=np.float64)
    r_east, r_north = radii_m(lat)
    out = np.empty((len(nav_rows), 9))
    d_lon = nav_rows["lon_deg"].to_numpy(dtype=np.float64) - truth_rows["lon_deg"].to_numpy()
    d_lat = nav_rows["lat_deg"].to_numpy(dtype=np.float64) - truth_rows["lat_deg"].to_numpy()
    out[:, 0] = np.radians(d_lon) * (r_east + alt) * np.cos(lat)
    out[:, 1] = np.radians(d_lat) * (r_north + alt)
    out[:, 2] = nav_rows["alt_m"].to_numpy(dtype=np.float64) - alt
    v = ["v_east_mps", "v_north_mps", "v_up_mps"]
    out[:, 3:6] = nav_rows[v].to_numpy(dtype=np.float64) - truth_rows[v].to_numpy()
    skew = np.swapaxes(frame_matrices(truth_rows), 1, 2) @ frame_matrices(nav_rows)
    out[:, 6] = 0.5 * (skew[:, 2, 1] - skew[:, 1, 2])
    out[:, 7] = 0.5 * (skew[:, 0, 2] - skew[:, 2, 0])
    out[:, 8] = 0.5 * (skew[:, 1, 0] - skew[:, 0, 1])
    return out


def _consistency(campaign, result):
    """(len(grid), len(CONSISTENCY)) of an AidedNavigation (CONSISTENCY's columns)."""
    frame = result.navigation.frame
    t_nav = frame["t_s"].to_numpy()
    t_grid = t_nav[campaign.grid]
    t_cov = result.sigma["t_s"].to_numpy()
    j = np.searchsorted(t_cov, t_grid + 1e-9, side="right") - 1
    if (j < 0).any():
        raise InputError(campaign.where, "the filter has no covariance at the end of alignment")
    rows = np.searchsorted(t_nav, t_cov[j] - 1e-9)
    samples = np.searchsorted(campaign.aiding.truth_samples["t_s"].to_numpy(), t_cov[j] - 1e-9)
    e = filter_errors(
        frame.iloc[rows].reset_index(drop=True),
        campaign.aiding.truth_samples.iloc[samples].reset_index(drop=True),
    )
    P = result.covariance[j]
    out = np.zeros((len(t_grid), len(CONSISTENCY)))
    out[:, 0] = t_cov[j]
    for b in range(3):
        block = slice(3 * b, 3 * b + 3)
        out[:, 1 + b] = nees(e[:, block], P[:, block, block])
    gnss = (result.updates["kind"] == "gnss").to_numpy()
    updates = result.updates[gnss]
    where = np.searchsorted(t_grid, updates["t_s"].to_numpy(), side="left")
    keep = (where > 0) & (where < len(t_grid))
    np.add.at(out[:, 4], where[keep], updates["nis"].to_numpy()[keep])
    np.add.at(out[:, 5], where[keep], 1.0)
    np.add.at(out[:, 6], where[keep], updates["dof"].to_numpy(dtype=np.float64)[keep])
    white = np.nan_to_num(result.innovations[gnss][keep])  # NaN past an update's dof
    slots = where[keep]
    np.add.at(out[:, 7], slots, np.sum(white * white, axis=1))
    for k, lag in enumerate(LAGS):
        np.add.at(out[:, 8 + k], slots[:-lag], np.sum(white[:-lag] * white[lag:], axis=1))
    return out


def aided_errors(campaign, log, seed, altimeter_m=None):
    """(len(grid), len(ERRORS) + len(CONSISTENCY)): the errors on the grid of ``log``
    navigated by the filter with the fixes of realization ``seed``, and the consistency
    columns."""
    aiding = campaign.aiding
    sequence = seed_sequence(seed, campaign.where)
    child = np.random.SeedSequence(sequence.entropy, spawn_key=(GNSS_CHILD,))
    fixes = simulate(aiding.truth, campaign.log, aiding.receiver, child, where=campaign.where)
    result = navigate_aided(
        log,
        campaign.start,
        campaign.config,
        fixes,
        aiding.settings,
        rate_hz=campaign.rate_hz,
        where=campaign.where,
        altimeter_m=altimeter_m,
        increments=aiding.increments,
    )
    rows = result.navigation.frame.iloc[campaign.grid].reset_index(drop=True)
    err = row_errors(campaign.truth_rows, rows, campaign.t0_s)[list(ERRORS)]
    return np.hstack([err.to_numpy(dtype=np.float64), _consistency(campaign, result)])


def reference_errors(campaign):
    """The errors on the grid of the navigation of the ideal log (the altimeter without
    noise): the navigator's own error, computed on the cluster like every realization; None
    for an aided campaign (its statistics have no covariance model to add it to)."""
    if campaign.aiding is not None:
        return None
    return navigate_errors(campaign, campaign.log, campaign.altimeter_m)


def realize(campaign, errors, seed):
    """Realization ``seed`` of the Monte Carlo.

    Parameters
    ----------
    campaign : Campaign
        The ideal log, the navigator's settings, the grid and the truth on it.
    errors : sensors.error_model.SensorErrors
        The sensor-error settings.
    seed : tuple of ints
        (S, k): the campaign's seed and the realization's number.

    Returns
    -------
    series : (len(grid), len(ERRORS)) array
        The errors of ERRORS at the grid rows (m, m/s, arcmin); with aiding, the columns of
        CONSISTENCY follow.
    drawn : (len(DRAWN_COLUMNS),) array
        The once-per-run draws (deg/h, m/s^2).
    """
    corrupted = corrupt_log(campaign.log, errors, seed, where=campaign.where)
    heights = altimeter_heights(campaign, seed)
    if campaign.aiding is not None:
        series = aided_errors(campaign, corrupted, seed, heights)
    else:
        series = navigate_errors(campaign, corrupted, heights)
    terms = drawn_terms(errors, seed)
    return series, np.concatenate([terms[key] for key in DRAWN])
