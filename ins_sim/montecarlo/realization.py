"""One realization of a Monte Carlo run, in memory: corrupt the ideal log with the seed (S, k),
align and navigate it (nav.navigator.navigate), score it against truth (scoring.nav_errors)
and keep the errors on a coarse grid. The same function runs on every Dask worker.

Random draws of realization k of a campaign of seed S: the sensor errors draw from
numpy.random.SeedSequence((S, k)) exactly as corrupt_log does from any seed (its eight
spawned streams); the altimeter's white noise of the baro modes draws standard_normal(n) from
the ninth child, SeedSequence((S, k), spawn_key=(8,)). Nothing depends on where or when the
realization runs.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ins_sim.files.imu_log import ImuLog
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import alignment_samples, navigate
from ins_sim.nav.start import StartPoint
from ins_sim.scoring.nav_errors import ERROR_COLUMNS, row_errors
from ins_sim.sensors.error_model import STREAMS, corrupt_log, drawn_terms, seed_sequence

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


def reference_errors(campaign):
    """The errors on the grid of the navigation of the ideal log (the altimeter without
    noise): the navigator's own error, computed on the cluster like every realization."""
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
        The errors of ERRORS at the grid rows (m, m/s, arcmin).
    drawn : (len(DRAWN_COLUMNS),) array
        The once-per-run draws (deg/h, m/s^2).
    """
    corrupted = corrupt_log(campaign.log, errors, seed, where=campaign.where)
    series = navigate_errors(campaign, corrupted, altimeter_heights(campaign, seed))
    terms = drawn_terms(errors, seed)
    return series, np.concatenate([terms[key] for key in DRAWN])
