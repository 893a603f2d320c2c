"""The precise method (nav.precise; docs/algorithms.md) against closed forms: classical coning
and sculling on an integrating IMU's exact increments (tests/motion.py), an hour at rest, and
step-by-step agreement with a plain re-implementation of the documented step.

Coning and sculling, both at Omega h = d: the first-order step (the manual's) misses, per unit
time, Omega sin^2(beta) (d - sin d) / (2 d) of heading (classical coning) and
A gamma0 (d - sin d) / (2 d) of vertical velocity (classical sculling; the rectified product
of a roll gamma0 sin(Omega t) and an East acceleration A sin(Omega t)). The two-sample
corrections remove all but (d - sin d)/2 - sin^2(d/2) sin(d)/3 = d^5/60 + ... of the
d (d - sin d)/2 = d^4/12 + ... per interval (docs/algorithms.md)."""

import math

import numpy as np
import pytest
from motion import (
    ALT_M,
    DT_S,
    LAT_DEG,
    LON_DEG,
    attitude_errors_rad,
    coning_L,
    coning_log,
    sculling_log,
    truth_row,
)
from scipy.linalg import expm
from synth import EARTH_RATE_RADPS, hat, helmert_g, stationary, turns
from units import MM

from ins_sim.files.imu_log import ImuLog
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint
from ins_sim.nav.vertical import loop_error_m

A, E2 = 6378137.0, 6.6943799901413e-3
START_S = 1.0
"""Log seconds before the truth start: the motion is under way and the sample before the start
feeds the first step's corrections."""
DURATION_S = 60.0


def first_order_miss(d):
    """(d - sin d) / (2 d): the first-order step's rectified miss per unit time, as a fraction
    of Omega sin^2(beta) (coning) or A gamma0 (sculling)."""
    return 0.5 * (1.0 - math.sin(d) / d)


def two_sample_miss(d):
    """What the two-sample corrections leave of it: [(d - sin d)/2 - sin^2(d/2) sin(d)/3] / d."""
    return (0.5 * (d - math.sin(d)) - math.sin(d / 2) ** 2 * math.sin(d) / 3.0) / d


def slope(t_s, y):
    """Least-squares slope of y(t)."""
    return np.polyfit(t_s - t_s[0], y, 1)[0]


def from_truth(log, truth, method, lookahead=False):
    return navigate(
        log,
        StartPoint(LAT_DEG, LON_DEG, ALT_M),
        NavigatorConfig(align_s=START_S, method=method, init="truth", lookahead=lookahead),
        truth=truth,
    ).frame


def test_classical_coning_drifts_the_manual_method_and_not_the_precise_one():
    beta, omega = math.radians(2.0), 2 * math.pi * 2.0
    d = omega * DT_S
    log = coning_log(beta, omega, START_S + DURATION_S)
    truth = truth_row(START_S, coning_L(START_S, beta, omega)[0], (0.0, 0.0, 0.0))
    drift = {}
    for method, lookahead in (("manual", False), ("precise", False), ("precise", True)):
        frame = from_truth(log, truth, method, lookahead)
        t = frame["t_s"].to_numpy()
        errors = attitude_errors_rad(frame, coning_L(t, beta, omega))
        drift[method, lookahead] = slope(t, errors[:, 2])
    classical = -omega * math.sin(beta) ** 2 * first_order_miss(d)
    residual = -omega * math.sin(beta) ** 2 * two_sample_miss(d)
    assert classical < -1.0e-5  # 4 deg/h: the drift is really there
    # Relative tolerance 0.5 %: the closed forms are first order in beta^2 (1.2e-3 here).
    assert drift["manual", False] == pytest.approx(classical, rel=5e-3)
    assert drift["precise", False] == pytest.approx(residual, rel=5e-3)
    assert abs(residual) < 4e-3 * abs(classical)  # (Omega h)^2 / 5 of the classical drift
    # For a cone of constant angle the central slopes give the backward ones' correction.
    assert drift["precise", True] == pytest.approx(drift["precise", False], rel=1e-6)


def test_classical_sculling_drifts_the_manual_method_and_not_the_precise_one():
    gamma0, omega, accel = 5e-4, 2 * math.pi * 5.0, 50.0
    d = omega * DT_S
    log, velocity = sculling_log(gamma0, omega, accel, START_S + DURATION_S)
    L0 = turns(0.0, 0.0, gamma0 * math.sin(omega * START_S))
    truth = truth_row(START_S, L0, velocity(START_S)[0])
    drift = {}
    for method, lookahead in (("manual", False), ("precise", False), ("precise", True)):
        frame = from_truth(log, truth, method, lookahead)
        t = frame["t_s"].to_numpy()
        v_error = frame[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy() - velocity(t)
        drift[method, lookahead] = slope(t, v_error[:, 2])
    classical = accel * gamma0 * first_order_miss(d)
    residual = accel * gamma0 * two_sample_miss(d)
    assert classical > 1e-4  # m/s^2
    # 0.5 %: the free vertical channel's own growth, (t/571 s)^2/6 over the minute, is 0.2 %.
    assert drift["manual", False] == pytest.approx(classical, rel=5e-3)
    # 2 %: the residual's closed form leaves out the rotation's second-order term
    # g gamma0^2 d^2/12 and the extrapolated mid-interval velocity in V^2/R (each under 0.5 %
    # here) besides the vertical channel's 0.2 %; measured 0.9 %.
    assert drift["precise", False] == pytest.approx(residual, rel=0.02)
    assert residual < 0.025 * classical
    assert drift["precise", True] == pytest.approx(drift["precise", False], rel=1e-3)


@pytest.mark.parametrize(
    "lat_deg, psi_deg, theta_deg, gamma_deg", [(55.7, -30.0, 0.45, 0.0), (-75.0, 179.5, -1.0, 4.0)]
)
def test_an_hour_at_rest_stays_put(lat_deg, psi_deg, theta_deg, gamma_deg):
    log, _ = stationary(lat_deg, 150.0, psi_deg, theta_deg, gamma_deg, 180.0 + 3600.0)
    frame = navigate(
        log, StartPoint(lat_deg, 37.6, 150.0), NavigatorConfig(align_s=180.0, method="precise")
    ).frame
    lat = math.radians(lat_deg)
    w = math.sqrt(1 - E2 * math.sin(lat) ** 2)
    north = np.radians(frame["lat_deg"] - lat_deg) * (A * (1 - E2) / w**3 + 150.0)
    east = np.radians(frame["lon_deg"] - 37.6) * (A / w + 150.0) * math.cos(lat)
    assert len(frame) == 360000
    assert np.hypot(north, east).max() < 1 * MM
    # The unstable vertical channel grows rounding by e^(3600/571) ~ 550, as for the manual's.
    assert np.abs(frame["alt_m"] - 150.0).max() < 10 * MM


@pytest.mark.parametrize("vertical", ["free", "baro2", "baro3"])
def test_vertical_channel_under_a_bias_follows_the_closed_forms(vertical):
    """A 1 mg bias of the vertical accelerometer after the alignment of a level hour at rest,
    the altimeter the true height: the height error of each vertical mode is the closed form of
    nav.vertical (docs/algorithms.md, "Baro-aided vertical channel"), as for the manual's."""
    bias = 1e-3 * 9.80665
    log, _ = stationary(LAT_DEG, ALT_M, -30.0, 0.0, 0.0, 180.0 + 3600.0)
    f = log.f_mps2.copy()
    f[18000:, 2] += bias  # z3 is Up for a level attitude
    frame = navigate(
        ImuLog(log.t_s, log.omega_dps, f),
        StartPoint(LAT_DEG, LON_DEG, ALT_M),
        NavigatorConfig(align_s=180.0, method="precise", vertical=vertical),
        altimeter_m=np.full(len(log), ALT_M),
    ).frame
    t = frame["t_s"].to_numpy() - 180.0
    error = frame["alt_m"].to_numpy() - ALT_M
    expected = loop_error_m(vertical, bias, t)
    # 1 % of the largest error: the closed forms leave out the Coriolis coupling with the
    # climb rate and the loops' terms taken at t_i (docs/algorithms.md).
    assert np.abs(error - expected).max() < 0.01 * np.abs(expected).max()


def reference_precise(omega_radps, f_mps2, dt_s, L0, lat, lon, h, v0, before):
    """The precise step of docs/algorithms.md written out plainly, scipy's expm for the
    rotations; the manual's gravity (eq. 2.1). Returns rows (lat, lon, h, V, L21, L22, L13)."""

    def radii(phi):
        w2 = 1 - E2 * math.sin(phi) ** 2
        return A / math.sqrt(w2), A * (1 - E2) / w2**1.5

    def cross_matrix(x):
        return -hat(x)  # the usual cross-product matrix

    a_z, a_x, v = L0.copy(), np.eye(3), np.array(v0, dtype=float)
    previous = (lat, h, v.copy(), 1.0)
    a_prev, w_prev = before[0] * before[2], before[1] * before[2]
    rows = []
    for i in range(len(omega_radps)):
        L = a_z @ a_x.T
        rows.append([lat, lon, h, *v, L[1, 0], L[1, 1], L[0, 2]])
        a, w = omega_radps[i] * dt_s, f_mps2[i] * dt_s
        phi = a + np.cross(a_prev, a) / 12
        w_b = w + np.cross(a, w) / 2 + (np.cross(a_prev, w) + np.cross(w_prev, a)) / 12
        lat_p, h_p, v_p, dt_p = previous
        x = 0.5 * dt_s / dt_p
        lat_m, h_m, v_m = lat + x * (lat - lat_p), h + x * (h - h_p), v + x * (v - v_p)
        r_e, r_n = radii(lat_m)
        big_omega = np.array(
            [-v_m[1] / (r_n + h_m), v_m[0] / (r_e + h_m), v_m[0] * math.tan(lat_m) / (r_e + h_m)]
        )
        u = EARTH_RATE_RADPS * np.array([0.0, math.cos(lat_m), math.sin(lat_m)])
        zeta = (big_omega + u) * dt_s
        f_x = (np.eye(3) - cross_matrix(zeta) / 2) @ L.T @ w_b
        g = np.array([0.0, 0.0, -helmert_g(lat_m, h_m)])
        previous = (lat, h, v.copy(), dt_s)
        v_new = v + f_x + (g + hat(big_omega + 2 * u) @ v_m) * dt_s
        h_new = h + (v[2] + v_new[2]) / 2 * dt_s
        lat_new = lat + (v[1] + v_new[1]) / 2 * dt_s / (r_n + (h + h_new) / 2)
        lon += (v[0] + v_new[0]) / 2 * dt_s / ((r_e + (h + h_new) / 2) * math.cos(lat_m))
        lat, h, v = lat_new, h_new, v_new
        a_z = expm(hat(phi)) @ a_z
        a_x = expm(hat(zeta)) @ a_x
        a_prev, w_prev = a, w
    return np.array(rows)


def test_kernel_is_the_documented_step():
    rng = np.random.default_rng(7)
    align_log, _ = stationary(LAT_DEG, ALT_M, -30.0, 0.45, 0.0, 180.0)
    n = 400
    omega_dps = align_log.omega_dps[0] + np.cumsum(rng.normal(scale=0.5, size=(n, 3)), axis=0)
    f_mps2 = align_log.f_mps2[0] + np.cumsum(rng.normal(scale=0.2, size=(n, 3)), axis=0)
    log = ImuLog(
        np.arange(18000 + n) * 0.01,
        np.vstack([align_log.omega_dps, omega_dps]),
        np.vstack([align_log.f_mps2, f_mps2]),
    )
    nav = navigate(
        log, StartPoint(LAT_DEG, LON_DEG, ALT_M), NavigatorConfig(align_s=180.0, method="precise")
    )
    before = (np.radians(align_log.omega_dps[-1]), align_log.f_mps2[-1], 0.01)
    ref = reference_precise(
        np.radians(omega_dps),
        f_mps2,
        0.01,
        nav.alignment.L,
        math.radians(LAT_DEG),
        math.radians(LON_DEG),
        ALT_M,
        (0.0, 0.0, 0.0),
        before,
    )
    fr = nav.frame
    np.testing.assert_allclose(np.radians(fr["lat_deg"]), ref[:, 0], rtol=0, atol=1e-14)
    np.testing.assert_allclose(np.radians(fr["lon_deg"]), ref[:, 1], rtol=0, atol=1e-14)
    np.testing.assert_allclose(fr["alt_m"], ref[:, 2], rtol=0, atol=1e-8)
    np.testing.assert_allclose(
        fr[["v_east_mps", "v_north_mps", "v_up_mps"]], ref[:, 3:6], rtol=0, atol=1e-9
    )
    psi_ref = np.arctan2(-ref[:, 6], ref[:, 7])
    np.testing.assert_allclose(np.radians(fr["psi_deg"]), psi_ref, rtol=0, atol=1e-12)
    assert np.abs(fr["v_north_mps"]).max() > 1.0  # it really moved
