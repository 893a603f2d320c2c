"""The Kalman fine alignment and the rest after it, started from the manual's analytic
alignment (eqs. 3.1-3.3), not from the truth: the filter's tilt sigma against the alignment's
closed form "level error = accelerometer bias / g" (docs/studies/alignment.md), and a Monte
Carlo of the tactical model's matched part (tests/filter_mc.py's ERRORS) at rest: the averaged
NEES of the attitude inside its chi^2 95 % band (Bar-Shalom et al. 2001, section 5.4), those of
position and velocity not above theirs. A filter told a ten times better accelerometer fails
the same check. Then the same start before a flight (tests/aided_flight.py's
rest_then_flight: a run-up and S-turns with 1 Hz fixes): position and velocity NEES in their
bands, the attitude's not yet while the heading converges from the alignment's 7.5 deg (a
strict xfail recording the figure); and JSBSim's take-off inside its 3 sigma (slow).

At rest the levelling and zero-velocity updates see the tilt and the accelerometer bias only
as g x phi - C db_a (docs/filter.md, "Fine alignment"): the covariance must keep the two
correlated, and the tilt sigma must stay b/g however long the aircraft stands. A levelling
update with the wrong sign of its tilt columns made the zero-velocity updates after the
alignment "see" the tilt apart from the bias: sigma 0.4' against errors of 3' (this test's
first version failed there)."""

import json
import math
import shutil

import numpy as np
import pandas as pd
import pytest
from aided_flight import ALT_M as FLIGHT_ALT_M
from aided_flight import LAT_DEG as FLIGHT_LAT_DEG
from aided_flight import LON_DEG as FLIGHT_LON_DEG
from aided_flight import rest_then_flight
from filter_mc import ERRORS, errors_of
from flights import flown
from synth import helmert_g, stationary

from ins_sim.analysis.consistency import averaged_band, nees, share_inside
from ins_sim.app import corrupt as corrupt_app
from ins_sim.app import gnss as gnss_app
from ins_sim.files.tables import NAV_COLUMNS
from ins_sim.flight.gnss import simulate
from ins_sim.nav.aided import START_SIGMA_M, FilterSettings, GnssNoise, navigate_aided
from ins_sim.nav.attitude import attitude_angles
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import radii_m
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.error_model import (
    corrupt_log,
    drawn_terms,
    errors_from_mapping,
    errors_to_mapping,
)
from ins_sim.sensors.gnss import GnssSettings
from ins_sim.sensors.presets import PRESETS

pytestmark = pytest.mark.xdist_group("filter")
"""One worker for the filter's tests: its compiled loop is compiled once (about 20 s cold)."""

LAT_DEG, LON_DEG, ALT_M = 55.7, 37.6, 150.0
ANGLES_DEG = (-30.0, 0.45, 0.0)
"""psi, theta, gamma of the stationary runs the CLI's tests use (conftest.make_run)."""
ALIGN_S, REST_S = 180.0, 60.0
N_RUNS = 40
NOISE = GnssNoise(2.1, 3.6, 0.05)
NO_FIXES = pd.DataFrame({c: np.zeros(0) for c in ("t_s", "lat_deg", "lon_deg", "alt_m")})
BLOCKS = {"position": slice(0, 3), "velocity": slice(3, 6), "attitude": slice(6, 9)}
CONFIG = NavigatorConfig(method="precise", align_s=ALIGN_S)


def _rest():
    """(ideal log, truth frame) of the aircraft at rest over the alignment and REST_S."""
    log, L = stationary(LAT_DEG, ALT_M, *ANGLES_DEG, ALIGN_S + REST_S)
    psi, theta, gamma = (float(np.degrees(a[0])) for a in attitude_angles(L[None]))
    n = len(log)
    truth = pd.DataFrame({c: np.zeros(n) for c in NAV_COLUMNS})
    truth["t_s"] = log.t_s
    truth["lat_deg"], truth["lon_deg"], truth["alt_m"] = LAT_DEG, LON_DEG, ALT_M
    truth["psi_deg"], truth["theta_deg"], truth["gamma_deg"] = psi, theta, gamma
    return log, truth


def _start(rng, lat_deg=LAT_DEG, lon_deg=LON_DEG, alt_m=ALT_M):
    """The start point given to the filter: the truth's, off by the filter's own prior of
    START_SIGMA_M per axis (a surveyed point), so that the position's NEES can be checked."""
    d = rng.normal(0.0, START_SIGMA_M, 3)
    lat = math.radians(lat_deg)
    r_east, r_north = radii_m(lat)
    return StartPoint(
        lat_deg + math.degrees(d[1] / (r_north + alt_m)),
        lon_deg + math.degrees(d[0] / ((r_east + alt_m) * math.cos(lat))),
        alt_m + d[2],
    )


def _after_alignment(result, truth):
    """(errors (K, 9), covariances (K, 9, 9)) at the grid points after the alignment."""
    t_grid = result.sigma["t_s"].to_numpy()
    after = t_grid > ALIGN_S + 1e-6
    frame = result.navigation.frame
    rows = np.searchsorted(frame["t_s"].to_numpy(), t_grid[after] - 1e-6)
    truth_rows = np.searchsorted(truth["t_s"].to_numpy(), t_grid[after] - 1e-6)
    errors = errors_of(
        frame.iloc[rows].reset_index(drop=True), truth.iloc[truth_rows].reset_index(drop=True)
    )
    return errors, result.covariance[after]


def _monte_carlo(told):
    """Errors (N, K, 9) and covariances (N, K, 9, 9) at the grid points after the alignment,
    the logs drawn from ERRORS (seeds 3000 + k), the filter told ``told``."""
    log, truth = _rest()
    settings = FilterSettings(told, NOISE)
    errors, covariances = [], []
    for k in range(N_RUNS):
        bad = corrupt_log(log, ERRORS, 3000 + k)
        start = _start(np.random.default_rng(4000 + k))
        e, P = _after_alignment(navigate_aided(bad, start, CONFIG, NO_FIXES, settings), truth)
        errors.append(e)
        covariances.append(P)
    return np.stack(errors), np.stack(covariances)


@pytest.fixture(scope="module")
def matched():
    return _monte_carlo(ERRORS)


def test_the_bias_estimates_in_the_alignment_are_the_filters():
    """filter-NAME.csv's bias rows in the alignment, before the estimate is fed back: the
    accelerometer's, against the turn-on biases each log was drawn with (no Gauss-Markov part
    here, so the draw is the truth), within 4 sigma on every axis at the alignment's last
    point. The vertical one is seen through gravity, down to g sigma_tilt sin(theta) =
    8e-5 m/s^2 (the z axis pitched 0.45 deg mixes it with the tilt: 1 % of its prior). The rows
    once showed the bias in effect without the pending estimate: 230 sigma off."""
    log, _ = _rest()
    errors = errors_from_mapping(
        {
            key: value
            for key, value in errors_to_mapping(ERRORS).items()
            if "instability" not in key and "bias_time" not in key
        },
        "test",
    )
    for seed in range(3100, 3106):
        result = navigate_aided(
            corrupt_log(log, errors, seed),
            StartPoint(LAT_DEG, LON_DEG, ALT_M),
            CONFIG,
            NO_FIXES,
            FilterSettings(errors, NOISE),
        )
        biases = result.biases[result.biases["t_s"] < ALIGN_S - 1e-6].iloc[-1]
        truth = drawn_terms(errors, seed)["accel_turn_on_bias_mps2"]
        for k in range(3):
            z = (biases[f"accel_bias_z{k + 1}_mps2"] - truth[k]) / biases[
                f"sigma_accel_bias_z{k + 1}_mps2"
            ]
            assert abs(z) < 4.0, (seed, k, z)
        assert biases["sigma_accel_bias_z3_mps2"] < 0.02 * errors.accel_turn_on_bias_mps2[2]


def test_the_tilt_sigma_stays_the_accelerometer_bias_over_g():
    """After the alignment and through a minute at rest the filter's pitch and roll sigma is
    the closed form b/g (docs/studies/alignment.md), b the accelerometer bias's sigma (the
    random constant and the Gauss-Markov part of ERRORS); the zero-rate update's own
    levelling (u sin phi phi_E against a 1.1 deg/h gyro bias) adds under 0.1 %."""
    log, _ = _rest()
    result = navigate_aided(
        corrupt_log(log, ERRORS, 7),
        StartPoint(LAT_DEG, LON_DEG, ALT_M),
        CONFIG,
        NO_FIXES,
        FilterSettings(ERRORS, NOISE),
    )
    b = math.hypot(ERRORS.accel_turn_on_bias_mps2[0], ERRORS.accel_bias_instability_mps2[0])
    closed_arcmin = math.degrees(b / helmert_g(math.radians(LAT_DEG), ALT_M)) * 60.0
    sigma = result.sigma[result.sigma["t_s"] >= ALIGN_S - 1e-6]
    assert len(sigma) > REST_S / 2
    for column in ("sigma_theta_arcmin", "sigma_gamma_arcmin"):
        assert sigma[column].to_numpy() == pytest.approx(closed_arcmin, rel=0.05), column


def _averaged_nees(mc, name):
    errors, covariances = mc
    block = BLOCKS[name]
    return nees(errors[:, :, block], covariances[:, :, block, block]).mean(axis=0)


def test_the_averaged_attitude_nees_at_rest_inside_its_band(matched):
    assert share_inside(_averaged_nees(matched, "attitude"), averaged_band(N_RUNS, 3)) >= 0.9


@pytest.mark.parametrize("name", ["position", "velocity"])
def test_the_position_and_velocity_at_rest_not_overconfident(matched, name):
    """Only the upper side of the band: the zero-velocity updates assume a parked aircraft's
    sway of ZUPT_SIGMA_MPS (0.01 m/s), which this log, exactly at rest, does not have, so the
    filter is conservative here (velocity NEES under 0.9, position 1.5-2.4 against 3)."""
    values = _averaged_nees(matched, name)
    assert (values <= averaged_band(N_RUNS, 3)[1]).mean() >= 0.9, values


def test_a_filter_told_a_better_accelerometer_fails_the_check():
    """The check can fail: told accelerometer biases ten times smaller than the log's, the
    filter's tilt sigma is a tenth of the errors' and the attitude's NEES leaves its band."""
    mapping = errors_to_mapping(ERRORS)
    for key in ("accel_turn_on_bias_mps2", "accel_bias_instability_mps2"):
        mapping[key] = [0.1 * x for x in mapping[key]]
    values = _averaged_nees(_monte_carlo(errors_from_mapping(mapping, "test")), "attitude")
    assert share_inside(values, averaged_band(N_RUNS, 3)) < 0.1, values


MATCHED_TACTICAL = {
    k: v
    for k, v in PRESETS["tactical"]["errors"].items()
    if "scale_factor" not in k and "misalignment" not in k
}
"""The tactical preset without its scale factors and misalignments, which the filter does not
carry (docs/filter.md, "Limits")."""


@pytest.mark.slow
@pytest.mark.xdist_group("takeoff")
def test_the_takeoff_inside_3_sigma(tmp_path, run_cli):
    """JSBSim's take-off (tests/flights.py), aligned at rest by the filter from the analytic
    alignment, a matched tactical log, 1 Hz fixes with a 60 s outage and 2 % outliers of 50 m:
    every error of the filter and of the smoother lies inside its 3 sigma at least 95 % of the
    time (a consistent filter: 99.7 %; before the levelling update's sign was right, the
    filter's height 61 %, vertical velocity 5 % and roll 27 %, the smoother's roll 0 %)."""
    _, flown_dir = flown("takeoff")
    run = tmp_path / "takeoff"
    run.mkdir()
    for name in ("imu.txt", "truth.csv", "run.json"):
        shutil.copy(flown_dir / name, run / name)
    corrupt_app.run(run, errors=errors_from_mapping(MATCHED_TACTICAL, "test"), seed=1, name="tm")
    settings = GnssSettings(outages=((250.0, 60.0),), outlier_rate=0.02, outlier_m=50.0)
    gnss_app.write_gnss(run, settings, seed=4)
    status, _, err = run_cli(
        "navigate", run, "--imu", "imu-tm.txt", "--gnss", "gnss", "--smooth", "--no-report"
    )
    assert status == 0, err
    summary = json.loads((run / "summary.json").read_text())["aided"]
    for key in ("inside_3sigma", "smoothed_inside_3sigma"):
        shares = summary[key]
        assert len(shares) == 9
        assert min(shares.values()) >= 0.95, (key, shares)


FLIGHT_S = 360.0
FLIGHT_RUNS = 60
FLIGHT_NOISE = GnssNoise(2.1, 3.6, 0.05, lever_arm_m=(0.5, 2.0, 1.0), latency_s=0.05)


def _flight_mc(relinearize):
    """60 runs of tests/aided_flight.py's rest_then_flight (180 s at rest, a 40 s run-up to
    60 m/s, S-turns) with ERRORS and 1 Hz fixes, the filter aligned from the analytic
    alignment (once, or twice with ``relinearize``): errors and covariances after the
    alignment."""
    log, truth = rest_then_flight(ALIGN_S, FLIGHT_S)
    gnss = GnssSettings(lever_arm_m=FLIGHT_NOISE.lever_arm_m, latency_s=FLIGHT_NOISE.latency_s)
    settings = FilterSettings(ERRORS, FLIGHT_NOISE)
    errors, covariances = [], []
    for k in range(FLIGHT_RUNS):
        bad = corrupt_log(log, ERRORS, 1000 + k)
        fixes = simulate(truth, log, gnss, 2000 + k)
        start = _start(
            np.random.default_rng(4000 + k), FLIGHT_LAT_DEG, FLIGHT_LON_DEG, FLIGHT_ALT_M
        )
        result = navigate_aided(bad, start, CONFIG, fixes, settings, relinearize=relinearize)
        e, P = _after_alignment(result, truth)
        errors.append(e)
        covariances.append(P)
    return np.stack(errors), np.stack(covariances)


@pytest.fixture(scope="module")
def flight_mc():
    return _flight_mc(relinearize=True)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["position", "velocity"])
def test_the_flight_from_the_alignment_position_and_velocity_nees_in_band(flight_mc, name):
    values = _averaged_nees(flight_mc, name)
    assert share_inside(values, averaged_band(FLIGHT_RUNS, 3)) >= 0.9, values


@pytest.mark.slow
def test_the_flight_from_the_alignment_attitude_nees_in_band(flight_mc):
    values = _averaged_nees(flight_mc, "attitude")
    assert share_inside(values, averaged_band(FLIGHT_RUNS, 3)) >= 0.9, values


@pytest.mark.slow
def test_a_fine_alignment_linearised_once_is_overconfident_in_flight():
    """The same runs with the fine alignment linearised once, at the analytic alignment's
    heading, 7.5 deg off: the lever arm's heading at rest moves the estimate by degrees while
    the covariance keeps the analytic attitude's axes, and after the alignment the attitude
    NEES lies above its band much of the time (45 % measured; docs/filter.md, "Fine
    alignment"): the check sees it."""
    values = _averaged_nees(_flight_mc(relinearize=False), "attitude")
    low, high = averaged_band(FLIGHT_RUNS, 3)
    assert share_inside(values, (low, high)) < 0.75, values
    assert np.mean(values > high) > 0.25, values
