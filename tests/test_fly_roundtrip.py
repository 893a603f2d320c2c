"""The master test: the ideal logs of scenarios/takeoff.yaml and turns.yaml, navigated by the
manual's method with JSBSim's gravity, stay near the truth.

Error sources the bounds allow, and nothing else:
* the alignment on a real aircraft: at rest the 737 is not perfectly still (fuel burn slowly
  unloads the gear, pitching it by about a microradian in three minutes), which the gyros
  see as a rate error and the alignment turns into a heading error of a few thousandths of
  a degree (checked below against the motion the truth records); over the 40 km of the
  take-off that is metres across the track, over the 160 km of the turns about ten;
* the manual's explicit Euler method (one step per sample, right-hand sides at t_i), whose
  error grows in the take-off acceleration and the rotation;
* the unstable vertical channel (time constant sqrt(R/2g), about 570 s), which amplifies
  any vertical error.
The log itself is exact to far below these (test_fly_consistency.py); the manual's Earth
rate differs from JSBSim's by 4.3e-12 rad/s, which is negligible.
"""

import shutil

import numpy as np
import pytest
from flights import flown

from ins_sim.constants import EARTH_RATE_RADPS
from ins_sim.files import imu_log, tables
from ins_sim.files.tables import match_times
from ins_sim.nav.attitude import attitude_matrix
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import (
    gravity_jsbsim_enu_mps2,
    gravity_manual_mps2,
    position_errors_m,
    radii_m,
)
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.corrupt import corrupt_run
from ins_sim.sensors.error_model import errors_from_mapping

TOLERANCES = {
    # scenario: (horizontal m, vertical m, velocity m/s), measured on jsbsim 1.3.3:
    "takeoff": (10.0, 2.0, 0.05),  # 3.8 m, 0.57 m, 0.015 m/s after 392 s of flight
    "turns": (120.0, 10.0, 0.2),  # 52.5 m, 3.6 m, 0.066 m/s after 1413 s, two full turns included
}
VERTICAL_CHANNEL_REL_TOL = 0.15
"""The closed form below treats the gravity mismatch as constant; it changes with height."""

TAKEOFF = pytest.mark.xdist_group("takeoff")


def _navigated(gravity, name="takeoff"):
    _, run_dir = flown(name)
    log = imu_log.read_log(run_dir / "imu.txt")
    truth = tables.read_csv(run_dir / "truth.csv")
    settings = tables.read_json(run_dir / "run.json")
    result = navigate(
        log,
        StartPoint(**settings["start"]),
        NavigatorConfig(align_s=settings["align_s"], gravity=gravity),
    )
    t_rows, n_rows = match_times(truth, result.frame)
    col = lambda frame, names: frame[names].to_numpy()  # noqa: E731
    north, east, up = position_errors_m(
        *col(t_rows, ["lat_deg", "lon_deg", "alt_m"]).T,
        *col(n_rows, ["lat_deg", "lon_deg", "alt_m"]).T,
    )
    v_error = col(n_rows, ["v_east_mps", "v_north_mps", "v_up_mps"]) - col(
        t_rows, ["v_east_mps", "v_north_mps", "v_up_mps"]
    )
    return result, truth, settings, t_rows, np.hypot(north, east), up, v_error


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=pytest.mark.xdist_group(n)) for n in TOLERANCES]
)
def test_ideal_log_navigates_back_to_the_truth(name):
    horizontal_tol_m, vertical_tol_m, velocity_tol_mps = TOLERANCES[name]
    _result, _truth, _, t_rows, horizontal, up, v_error = _navigated("jsbsim", name)
    assert t_rows["t_s"].iloc[-1] - t_rows["t_s"].iloc[0] > 300.0
    assert horizontal.max() < horizontal_tol_m
    assert np.abs(up).max() < vertical_tol_m
    assert np.abs(v_error).max() < velocity_tol_mps


@TAKEOFF
def test_alignment_heading_error_is_the_aircrafts_own_motion():
    """The heading error is no larger than the aircraft's measured rotation rate in the
    alignment interval, divided by the horizontal Earth rate u cos(phi) (eq. 3.3)."""
    result, truth, settings, *_ = _navigated("jsbsim")
    n = int(round(settings["align_s"] * 100))
    ends = truth.iloc[[0, n - 1]]
    L = attitude_matrix(
        *(np.radians(ends[c].to_numpy()) for c in ("psi_deg", "theta_deg", "gamma_deg"))
    )
    turned_rad = np.arccos(np.clip(0.5 * (np.trace(L[1] @ L[0].T) - 1.0), -1.0, 1.0))
    rate_error_radps = turned_rad / settings["align_s"]
    heading_error_rad = abs(result.alignment.psi_rad - np.radians(truth["psi_deg"].iloc[0]))
    assert heading_error_rad <= rate_error_radps / (
        EARTH_RATE_RADPS * np.cos(np.radians(settings["start"]["lat_deg"]))
    )


@TAKEOFF
def test_manual_gravity_drives_the_vertical_channel_as_the_closed_form_says():
    """With the manual's gravity (eq. 2.1), weaker than JSBSim's by dg, the height error grows as
    dh = dg / k^2 (cosh(k t) - 1), k = sqrt(2 g / R), R the Gaussian mean radius sqrt(R_E R_N)
    (the unstable vertical channel)."""
    _, _, settings, t_rows, _, up_jsbsim, _ = _navigated("jsbsim")
    *_, up_manual, _ = _navigated("manual")
    lat = np.radians(settings["start"]["lat_deg"])
    alt = settings["start"]["alt_m"]
    g = np.linalg.norm(gravity_jsbsim_enu_mps2(lat, alt))
    dg = g - gravity_manual_mps2(lat, alt)
    r_east, r_north = radii_m(lat)
    k = np.sqrt(2.0 * g / np.sqrt(r_east * r_north))
    t = t_rows["t_s"].to_numpy() - t_rows["t_s"].iloc[0]
    expected = dg / k**2 * (np.cosh(k * t[-1]) - 1.0)
    assert expected > 5.0
    assert up_manual[-1] - up_jsbsim[-1] == pytest.approx(expected, rel=VERTICAL_CHANNEL_REL_TOL)


@TAKEOFF
def test_scenario_sensor_errors_give_a_second_log(tmp_path):
    """takeoff.yaml names a tactical IMU: fly writes imu-tactical.txt, the same bytes as
    ``corrupt`` gives on imu.txt with the scenario's seed, and records it in run.json."""
    _, run_dir = flown("takeoff")
    settings = tables.read_json(run_dir / "run.json")
    entry = settings["sensor_errors"]["tactical"]
    assert (
        entry["imu"] == "imu-tactical.txt"
        and entry["seed"] == settings["seed"]
        and entry["preset"] == "tactical"
    )
    copy = tmp_path / "copy"
    copy.mkdir()
    shutil.copy(run_dir / "imu.txt", copy / "imu.txt")
    shutil.copy(run_dir / "run.json", copy / "run.json")
    errors = errors_from_mapping({"preset": "tactical"}, "test")
    again = corrupt_run(copy, errors, settings["seed"], "again", preset="tactical")
    assert again.read_bytes() == (run_dir / "imu-tactical.txt").read_bytes()


@TAKEOFF
def test_jsbsim_gravity_model_is_the_flights_at_rest():
    """At rest the specific force is minus gravity. Rotated to geographic axes with the true
    attitude, the log's force must be the whole vector of earth.gravity_jsbsim_enu_mps2,
    its northward lean included (about 1 arcsec here: 5e-5 m/s^2)."""
    _, run_dir = flown("takeoff")
    log = imu_log.read_log(run_dir / "imu.txt")
    truth = tables.read_csv(run_dir / "truth.csv")
    n = int(tables.read_json(run_dir / "run.json")["align_s"] * 100)
    L = attitude_matrix(
        *(np.radians(truth[c].to_numpy()[:n]) for c in ("psi_deg", "theta_deg", "gamma_deg"))
    )
    f_x = np.einsum("nij,ni->nj", L, log.f_mps2[:n]).mean(axis=0)
    g_x = np.array(
        gravity_jsbsim_enu_mps2(np.radians(truth["lat_deg"].iloc[0]), truth["alt_m"].iloc[0])
    )
    assert g_x[1] < -4e-5  # the lean is really there
    np.testing.assert_allclose(f_x, -g_x, rtol=0, atol=1e-8)  # 1 micro-gal
