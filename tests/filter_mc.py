"""The Monte Carlo of the aided navigator on the synthetic flight (tests/aided_flight.py):
realisation k draws the sensor errors (sensors.error_model) and the GNSS fixes
(flight.gnss) from seeds (1000 + k, 2000 + k), navigates them with nav.aided, and keeps the
errors against the truth beside the filter's covariances, at the covariance grid's points."""

import math

import numpy as np
from aided_flight import ALT_M, LAT_DEG, LON_DEG, flight

from ins_sim.flight.gnss import simulate
from ins_sim.nav.aided import FilterSettings, navigate_aided
from ins_sim.nav.attitude import frame_matrices
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import radii_m
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.error_model import (
    COUPLING,
    corrupt_log,
    errors_from_mapping,
    errors_to_mapping,
)

ERRORS = errors_from_mapping(
    {
        "gyro_turn_on_bias_dph": [1.0] * 3,
        "gyro_arw_dprh": [0.125] * 3,
        "gyro_bias_instability_dph": [0.5] * 3,
        "gyro_bias_time_s": [300.0] * 3,
        "accel_turn_on_bias_mps2": [0.0098] * 3,
        "accel_vrw_mpsrh": [0.0198] * 3,
        "accel_bias_instability_mps2": [0.002] * 3,
        "accel_bias_time_s": [300.0] * 3,
    },
    "tests",
)
"""The tactical preset's biases and noises (sensors.presets), without its scale factors and
misalignments (drawn_calibration adds them), and with Gauss-Markov biases."""
CONFIG = NavigatorConfig(method="precise", init="truth", align_s=1.0)
START = StartPoint(LAT_DEG, LON_DEG, ALT_M)


def errors_of(frame, truth):
    """(K, 9) errors of navigation rows against the truth rows: position East, North, Up
    (m), velocity (m/s) and the attitude error phi with L_nav = L (E + [phi x]) (rad)."""
    lat = np.radians(truth["lat_deg"].to_numpy())
    alt = truth["alt_m"].to_numpy()
    r_east, r_north = radii_m(lat)
    out = np.empty((len(frame), 9))
    out[:, 0] = np.radians(frame["lon_deg"].to_numpy() - truth["lon_deg"].to_numpy()) * (
        (r_east + alt) * np.cos(lat)
    )
    out[:, 1] = np.radians(frame["lat_deg"].to_numpy() - truth["lat_deg"].to_numpy()) * (
        r_north + alt
    )
    out[:, 2] = frame["alt_m"].to_numpy() - alt
    v = ["v_east_mps", "v_north_mps", "v_up_mps"]
    out[:, 3:6] = frame[v].to_numpy() - truth[v].to_numpy()
    M = np.swapaxes(frame_matrices(truth), 1, 2) @ frame_matrices(frame)
    out[:, 6] = 0.5 * (M[:, 2, 1] - M[:, 1, 2])
    out[:, 7] = 0.5 * (M[:, 0, 2] - M[:, 2, 0])
    out[:, 8] = 0.5 * (M[:, 1, 0] - M[:, 0, 1])
    return out


def drawn_calibration(errors, seed):
    """``errors`` with each scale factor and misalignment drawn from N(0, setting^2) (the
    filter's prior, nav.aided._calibration_priors), seeded: a unit of the model's population,
    where sensors.error_model applies the settings themselves to every run."""
    rng = np.random.default_rng(seed)
    settings = errors_to_mapping(errors)
    for key in COUPLING:
        value = np.asarray(settings[key])
        settings[key] = (value * rng.standard_normal(value.shape)).tolist()
    return errors_from_mapping(settings, "drawn_calibration")


def monte_carlo(
    n_runs, gnss_settings, noise, duration_s, smooth=False, errors=ERRORS, log_errors=None
):
    """Per run: errors (K, 9) and covariances (K, 9, 9) at the grid points, the GNSS
    updates' NIS and whitened innovations, and the smoother's errors and covariances. The
    filter is told ``errors``; run k's log is corrupted by log_errors(k) (default the
    same)."""
    log, truth = flight(duration_s)
    settings = FilterSettings(errors, noise, smooth=smooth)
    out = {k: [] for k in ("t", "e", "P", "nis", "white", "es", "Ps", "sigma", "sigma_s")}
    for k in range(n_runs):
        bad = corrupt_log(log, errors if log_errors is None else log_errors(k), 1000 + k)
        fixes = simulate(truth, log, gnss_settings, 2000 + k)
        result = navigate_aided(bad, START, CONFIG, fixes, settings, truth=truth)
        t_grid = result.sigma["t_s"].to_numpy()
        frame = result.navigation.frame
        rows = np.searchsorted(frame["t_s"].to_numpy(), t_grid - 1e-6)
        truth_rows = np.searchsorted(truth["t_s"].to_numpy(), t_grid - 1e-6)
        t_truth = truth.iloc[truth_rows].reset_index(drop=True)
        out["t"].append(t_grid)
        out["e"].append(errors_of(frame.iloc[rows].reset_index(drop=True), t_truth))
        out["P"].append(result.covariance)
        out["sigma"].append(result.sigma)
        gnss = (result.updates["kind"] == "gnss").to_numpy()
        out["nis"].append(result.updates["nis"].to_numpy()[gnss])
        out["white"].append(result.innovations[gnss])
        if smooth:
            sframe = result.smoothed.frame
            out["es"].append(errors_of(sframe.iloc[rows].reset_index(drop=True), t_truth))
            out["Ps"].append(result.smoothed_covariance)
            out["sigma_s"].append(result.smoothed_sigma)
    shapes = {len(t) for t in out["t"]}
    assert len(shapes) == 1, "every run has the same grid"
    for key in ("t", "e", "P", "nis", "white", "es", "Ps"):
        if out[key]:
            out[key] = np.stack(out[key])
    return out


def standard_error_of_rms(n_runs):
    """Relative standard error of an RMS over n Gaussian samples: 1/sqrt(2n)."""
    return 1.0 / math.sqrt(2.0 * n_runs)
