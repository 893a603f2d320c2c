"""The manual's navigator (docs/algorithms.md): an hour at rest, Schuler oscillation from an
accelerometer bias, and step-by-step agreement with a plain re-implementation of section 3."""

import math

import numpy as np
import pytest
from scipy.linalg import expm
from synth import EARTH_RATE_RADPS, helmert_g, stationary
from units import MM

from ins_sim.files.imu_log import ImuLog
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import gravity_jsbsim_enu_mps2
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint

A, E2 = 6378137.0, 6.6943799901413e-3


def metres(frame, lat_deg, lon_deg, alt_m):
    """(north, east, up) offsets in m of the navigation from a fixed point (eq. 3.7 radii)."""
    lat = math.radians(lat_deg)
    w = math.sqrt(1 - E2 * math.sin(lat) ** 2)
    r_n, r_e = A * (1 - E2) / w**3, A / w
    north = np.radians(frame["lat_deg"].to_numpy() - lat_deg) * (r_n + alt_m)
    east = np.radians(frame["lon_deg"].to_numpy() - lon_deg) * (r_e + alt_m) * math.cos(lat)
    return north, east, frame["alt_m"].to_numpy() - alt_m


@pytest.mark.parametrize(
    "lat_deg, psi_deg, theta_deg, gamma_deg",
    [
        (0.0, 0.0, 0.0, 0.0),
        (55.7, -30.0, 0.45, 0.0),
        (-40.0, 135.0, 3.0, -2.0),
        (75.0, -179.5, -1.0, 4.0),
    ],
)
def test_an_hour_at_rest_stays_put(lat_deg, psi_deg, theta_deg, gamma_deg):
    log, _ = stationary(lat_deg, 150.0, psi_deg, theta_deg, gamma_deg, 180.0 + 3600.0)
    nav = navigate(
        log, StartPoint(lat_deg, 37.6, 150.0), NavigatorConfig(align_s=180.0, gravity="manual")
    )
    assert len(nav.frame) == 360000 and nav.frame["t_s"].iloc[0] == pytest.approx(180.0)
    north, east, up = metres(nav.frame, lat_deg, 37.6, 150.0)
    assert np.hypot(north, east).max() < 1 * MM
    # The vertical channel is unstable (time constant sqrt(R/2g) = 570 s): rounding at the
    # 1e-16 level grows by e^(3600/570) ~ 550 in an hour but stays far below a centimetre.
    assert np.abs(up).max() < 10 * MM


def test_schuler_oscillation_from_a_north_accelerometer_bias():
    """A bias b on the North accelerometer after alignment, at the equator (no Coriolis
    coupling between North and the other channels there): dN(t) = (b/w_s^2)(1 - cos w_s t),
    w_s^2 = g/(R_N + h) (Titterton & Weston 2nd ed. eq. 12.13; Schuler 1923)."""
    lat_deg, alt_m, b = 0.0, 0.0, 1e-3
    log, _ = stationary(lat_deg, alt_m, 0.0, 0.0, 0.0, 180.0 + 3600.0)
    f = log.f_mps2.copy()
    f[18000:, 1] += b  # z2 = North for this attitude
    nav = navigate(
        ImuLog(log.t_s, log.omega_dps, f),
        StartPoint(lat_deg, 0.0, alt_m),
        NavigatorConfig(align_s=180.0),
    )
    north, east, _ = metres(nav.frame, lat_deg, 0.0, alt_m)
    t = nav.frame["t_s"].to_numpy() - 180.0
    r_n = A * (1 - E2)
    w_s = math.sqrt(helmert_g(0.0, 0.0) / r_n)
    expected = b / w_s**2 * (1 - np.cos(w_s * t))
    amplitude = 2 * b / w_s**2
    assert np.abs(north - expected).max() < 0.02 * amplitude
    # Schuler period from the simulation: twice the time of the first peak of dN.
    period_min = 2 * t[np.argmax(north)] / 60.0
    assert period_min == pytest.approx(84.4, rel=0.02)
    assert period_min == pytest.approx(2 * math.pi / w_s / 60.0, rel=0.005)
    # East couples only through the vertical channel (v2^2/R feeds h, 2u v3 feeds East).
    assert np.abs(east).max() < 1e-3 * amplitude


def reference_navigation(omega_radps, f_mps2, dt_s, L0, lat, lon, h):
    """The manual's method (docs/algorithms.md) written out plainly, scipy's expm for eq. 3.12."""

    def hat(w):
        return np.array([[0, w[2], -w[1]], [-w[2], 0, w[0]], [w[1], -w[0], 0]])

    a_z, a_x, v = L0.copy(), np.eye(3), np.zeros(3)
    rows = []
    for i in range(len(omega_radps)):
        L = a_z @ a_x.T
        rows.append([lat, lon, h, *v, L[1, 0], L[1, 1], L[0, 2]])
        w2 = 1 - E2 * math.sin(lat) ** 2
        r_e, r_n = A / math.sqrt(w2), A * (1 - E2) / w2**1.5
        big_omega = np.array(
            [-v[1] / (r_n + h), v[0] / (r_e + h), v[0] * math.tan(lat) / (r_e + h)]
        )
        u = EARTH_RATE_RADPS * np.array([0.0, math.cos(lat), math.sin(lat)])
        g = np.array([0.0, 0.0, -helmert_g(lat, h)])
        dv = hat(big_omega + 2 * u) @ v + g + L.T @ f_mps2[i]
        lat, lon, h = (
            lat + v[1] / (r_n + h) * dt_s,
            lon + v[0] / ((r_e + h) * math.cos(lat)) * dt_s,
            h + v[2] * dt_s,
        )
        v = v + dv * dt_s
        a_z = expm(hat(omega_radps[i]) * dt_s) @ a_z
        a_x = expm(hat(big_omega + u) * dt_s) @ a_x
    return np.array(rows)


def test_kernel_is_the_manuals_algorithm_step_by_step():
    rng = np.random.default_rng(3)
    lat_deg, lon_deg, alt_m = 55.7, 37.6, 150.0
    align_log, _ = stationary(lat_deg, alt_m, -30.0, 0.45, 0.0, 180.0)
    n = 3000
    omega_dps = align_log.omega_dps[0] + np.cumsum(rng.normal(scale=0.05, size=(n, 3)), axis=0)
    f_mps2 = align_log.f_mps2[0] + np.cumsum(rng.normal(scale=0.02, size=(n, 3)), axis=0)
    log = ImuLog(
        np.arange(18000 + n) * 0.01,
        np.vstack([align_log.omega_dps, omega_dps]),
        np.vstack([align_log.f_mps2, f_mps2]),
    )
    nav = navigate(log, StartPoint(lat_deg, lon_deg, alt_m), NavigatorConfig(align_s=180.0))
    ref = reference_navigation(
        np.radians(omega_dps),
        f_mps2,
        0.01,
        nav.alignment.L,
        math.radians(lat_deg),
        math.radians(lon_deg),
        alt_m,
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


def test_gravity_models_move_the_channels_they_should():
    """The log is made with eq. 2.1. Somigliana's gravity is normal to the ellipsoid too: it
    moves the vertical, by h ~ dg t^2 / 2, and through Coriolis nothing but East. JSBSim's
    leans North by g_N (its plumb line):
    the North velocity grows as g_N t (the Schuler loop is still far off after a minute)."""
    log, _ = stationary(45.0, 0.0, 0.0, 0.0, 0.0, 180.0 + 60.0)
    frames = {
        g: navigate(
            log, StartPoint(45.0, 0.0, 0.0), NavigatorConfig(align_s=180.0, gravity=g)
        ).frame
        for g in ("manual", "somigliana", "jsbsim")
    }
    up = {g: f["alt_m"].iloc[-1] for g, f in frames.items()}
    assert abs(up["manual"]) < 1e-6
    dg = 9.80619920 - helmert_g(math.radians(45.0), 0.0)  # Somigliana at 45 deg, TR8350.2
    assert up["somigliana"] == pytest.approx(-dg * 60.0**2 / 2, rel=0.01)
    assert np.abs(frames["manual"][["v_east_mps", "v_north_mps"]].to_numpy()).max() < 1e-9
    # Coriolis (eq. 3.14, hat(2u) V) turns the vertical velocity into East: v_E' = -2u cos(phi) v_U.
    somi = frames["somigliana"]
    coupled = -2 * EARTH_RATE_RADPS * math.cos(math.radians(45.0)) * somi["alt_m"].iloc[-1]
    assert somi["v_east_mps"].iloc[-1] == pytest.approx(coupled, rel=0.01)
    assert abs(somi["v_north_mps"].iloc[-1]) < 1e-2 * abs(
        coupled
    )  # second order: 2u sin(phi) v_E t
    _, g_north, _ = gravity_jsbsim_enu_mps2(math.radians(45.0), 0.0)
    assert frames["jsbsim"]["v_north_mps"].iloc[-1] == pytest.approx(g_north * 60.0, rel=0.01)
