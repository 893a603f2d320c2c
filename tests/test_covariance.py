"""The covariance model of the Monte Carlo (ins_sim/analysis/covariance.py) against things
computed another way: its Jacobian against finite differences of the navigator's equations
written out again here, its angle map against finite differences of the angles, and its
standard deviations against the Schuler closed forms of white noise and turn-on biases at
rest (docs/montecarlo.md derives them)."""

import math

import numpy as np
import pytest
from synth import EARTH_RATE_RADPS, hat, helmert_g

from ins_sim.analysis.covariance import (
    OUTPUTS,
    angle_jacobian,
    covariance_model,
    navigation_jacobian,
)
from ins_sim.flight.stationary import stationary
from ins_sim.nav.attitude import attitude_angles, attitude_matrix
from ins_sim.sensors.error_model import SensorErrors

A_M, E2 = 6378137.0, 6.6943799901413e-3  # WGS-84 (manual section 2)
ALIGN_S = 180.0
RATE_HZ = 100.0
ARCMIN = math.radians(1.0 / 60.0)


def radii(lat):
    """(R_E, R_N) of eq. 3.7, written out again."""
    w = math.sqrt(1.0 - E2 * math.sin(lat) ** 2)
    return A_M / w, A_M * (1.0 - E2) / w**3


def frame_rate(v, lat, h, earth_factor):
    """Omega_x + earth_factor u_x (eq. 3.6 and section 3.2)."""
    r_e, r_n = radii(lat)
    omega = np.array([-v[1] / (r_n + h), v[0] / (r_e + h), v[0] * math.tan(lat) / (r_e + h)])
    u = np.array([0.0, math.cos(lat), math.sin(lat)]) * EARTH_RATE_RADPS
    return omega + earth_factor * u


def rhs(x, f_enu):
    """(alpha's frame-rate term, V', (phi, lambda, h)') of the navigator at state x =
    (alpha (3), V (3), phi, lambda, h): eqs. 3.14, 3.15 with the computed specific force
    (E - hat(alpha)) f_x and the frame-rate part -w_x(V, phi, h) of the attitude error."""
    alpha, v, (lat, _, h) = x[0:3], x[3:6], x[6:9]
    r_e, r_n = radii(lat)
    g = np.array([0.0, 0.0, -helmert_g(lat, h)])
    dv = hat(frame_rate(v, lat, h, 2.0)) @ v + g + (np.eye(3) - hat(alpha)) @ f_enu
    dp = np.array([v[1] / (r_n + h), v[0] / ((r_e + h) * math.cos(lat)), v[2]])
    return np.concatenate([-frame_rate(v, lat, h, 1.0), dv, dp])


@pytest.mark.parametrize("lat_deg", [0.0, 55.7, -71.0])
def test_jacobian_is_the_derivative_of_the_navigators_equations(lat_deg):
    lat = math.radians(lat_deg)
    v = np.array([180.0, -95.0, 6.0])
    f_enu = np.array([0.8, -1.3, 9.9])
    x0 = np.concatenate([np.zeros(3), v, [lat, 0.4, 3200.0]])
    F = navigation_jacobian([lat], [3200.0], [v], [f_enu])[0]
    steps = np.array([1e-6] * 3 + [1e-3] * 3 + [1e-8, 1e-8, 1e-2])
    numeric = np.column_stack(
        [
            (rhs(x0 + steps[k] * np.eye(9)[k], f_enu) - rhs(x0 - steps[k] * np.eye(9)[k], f_enu))
            / (2.0 * steps[k])
            for k in range(9)
        ]
    )
    # alpha rows: -d w_x / d(V, p) from the differences; the alpha-alpha block is hat(w_x),
    # the Poisson equation's own term (studies/attitude.py)
    numeric[0:3, 0:3] = hat(frame_rate(v, lat, 3200.0, 1.0))
    scale = np.maximum(np.abs(numeric), np.abs(F[:9, :9]))
    # central differences are exact to 1e-9 relative here (third derivatives times h^2)
    assert np.all(np.abs(F[:9, :9] - numeric) <= 1e-6 * scale + 1e-13)


def test_angle_map_is_the_derivative_of_the_angles():
    L = attitude_matrix(math.radians(-123.0), math.radians(14.0), math.radians(-35.0))
    J = angle_jacobian(L[None])[0]
    eps = 1e-7
    numeric = np.column_stack(
        [
            (
                np.array(attitude_angles(L @ (np.eye(3) + hat(eps * e))))
                - np.array(attitude_angles(L @ (np.eye(3) - hat(eps * e))))
            )
            / (2.0 * eps)
            for e in np.eye(3)
        ]
    )
    # first-order map: the difference quotient is exact to eps^2 ~ 1e-14
    np.testing.assert_allclose(J, numeric, rtol=1e-6, atol=1e-9)


def at_rest(errors, lat_deg, nav_s, step_s=60.0):
    """The model along an aircraft at rest, level, heading North (instrument axes = East,
    North, Up); returns (navigation times s, Model)."""
    log, truth = stationary(lat_deg, 0.0, 0.0, 0.0, 0.0, 0.0, ALIGN_S + nav_s)
    grid = np.arange(0, int(nav_s * RATE_HZ), int(step_s * RATE_HZ))
    return grid / RATE_HZ, covariance_model(log, truth, ALIGN_S, RATE_HZ, errors, grid)


NAV_S = 1200.0
CLOSED_FORM_TOLERANCE = 0.01
"""The closed forms leave out the Coriolis coupling into the vertical channel and the Earth
rate's (u t)^2 turn of the tilt into azimuth: below 0.5 % after 20 min at the equator."""


def test_white_accelerometer_noise_gives_the_schuler_random_walk():
    """East VRW N at the equator: the alignment tilts by the interval's mean noise (variance
    N^2/T_a), then dE'' + w^2 dE = -g alpha2(0) + n: Var dE = N^2/T_a ((1 - cos wt)/w^2)^2 +
    N^2 (t/2 - sin(2wt)/(4w))/w^2, w^2 = g/R_E."""
    vrw_mpsrh = 0.065 * 0.3048
    t, model = at_rest(SensorErrors(accel_vrw_mpsrh=(vrw_mpsrh, 0.0, 0.0)), 0.0, NAV_S)
    n = vrw_mpsrh / 60.0
    w = math.sqrt(helmert_g(0.0, 0.0) / radii(0.0)[0])
    variance = (
        n**2 / ALIGN_S * ((1 - np.cos(w * t)) / w**2) ** 2
        + n**2 * (t / 2 - np.sin(2 * w * t) / (4 * w)) / w**2
    )
    east = model.std[:, OUTPUTS.index("east_m")]
    np.testing.assert_allclose(east[1:], np.sqrt(variance[1:]), rtol=CLOSED_FORM_TOLERANCE)
    assert np.all(model.std[:, OUTPUTS.index("north_m")] < 1e-3 * east.max())


def test_white_gyro_noise_gives_the_schuler_random_walk():
    """East-axis ARW N at the equator: dN'' + w^2 dN = -g int(nu - nu_mean), the alignment's
    heading error nu_mean/u adding -nu_mean to the tilt rate: Var dN = R^2 N^2 (3t/2 -
    2 sin(wt)/w + sin(2wt)/(4w)) + R^2 N^2/T_a (t - sin(wt)/w)^2, w^2 = g/R_N."""
    arw_dprh = 0.125
    t, model = at_rest(SensorErrors(gyro_arw_dprh=(arw_dprh, 0.0, 0.0)), 0.0, NAV_S)
    n = math.radians(arw_dprh) / 60.0
    r_n = radii(0.0)[1]
    w = math.sqrt(helmert_g(0.0, 0.0) / r_n)
    variance = (r_n * n) ** 2 * (1.5 * t - 2 * np.sin(w * t) / w + np.sin(2 * w * t) / (4 * w)) + (
        r_n * n
    ) ** 2 / ALIGN_S * (t - np.sin(w * t) / w) ** 2
    north = model.std[:, OUTPUTS.index("north_m")]
    np.testing.assert_allclose(north[1:], np.sqrt(variance[1:]), rtol=CLOSED_FORM_TOLERANCE)
    # the heading error of the alignment: the mean noise over the Earth rate, N/(u sqrt(T_a))
    psi = model.std[0, OUTPUTS.index("psi_arcmin")] * ARCMIN
    assert psi == pytest.approx(n / (EARTH_RATE_RADPS * math.sqrt(ALIGN_S)), rel=1e-6)


def test_turn_on_biases_at_rest_are_absorbed_by_the_alignment():
    """At rest the alignment levels on the biased accelerometers and finds North on the biased
    gyros, so a horizontal accelerometer bias and an East gyro bias drive no position error
    to first order; what they leave are the alignment's angles (studies/alignment.py):
    theta = b2/g, gamma = -b1/g, psi = d1/(u cos(phi)) - b1 tan(phi)/g."""
    lat = math.radians(55.7)
    b, d_dph = 1e-3 * 9.80665, 1.0
    errors = SensorErrors(accel_turn_on_bias_mps2=(b, b, 0.0), gyro_turn_on_bias_dph=(d_dph, 0, 0))
    _, model = at_rest(errors, 55.7, 600.0)
    g = helmert_g(lat, 0.0)
    d = math.radians(d_dph) / 3600.0
    expected = {
        "theta_arcmin": b / g,
        "gamma_arcmin": b / g,
        "psi_arcmin": math.hypot(d / (EARTH_RATE_RADPS * math.cos(lat)), b * math.tan(lat) / g),
    }
    for name, value in expected.items():
        assert model.std[0, OUTPUTS.index(name)] * ARCMIN == pytest.approx(value, rel=1e-3)
    # without the alignment's compensation the North error would reach b t^2/2 = 1.8 km
    horizontal = np.hypot(model.std[:, 0], model.std[:, 1])
    assert horizontal.max() < 1e-2 * b * 600.0**2 / 2


def test_no_sensor_errors_no_model_error():
    """Without sensor errors the model stays at zero: the navigator's own error (of its Euler
    steps and gravity) is not its part but the ideal log's navigation's."""
    _, model = at_rest(SensorErrors(), 30.0, 120.0)
    assert np.all(model.std == 0.0) and np.all(model.mean == 0.0)
