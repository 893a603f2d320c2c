"""The aided navigator's parts (nav.aided, nav.filter_kernel), each against
something independent: the fine alignment's heading sigma
against the closed form of docs/studies/alignment.md; the gate against the outliers the GNSS
simulation injected; the covariance discretisation against Van Loan's matrix exponential;
bad settings against their one-line errors."""

import json
import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from aided_flight import flight
from filter_mc import CONFIG, ERRORS, START
from scipy.linalg import expm
from scipy.spatial.transform import Rotation
from synth import EARTH_RATE_RADPS, helmert_g, stationary

from ins_sim.exceptions import InputError
from ins_sim.flight.gnss import simulate
from ins_sim.nav.aided import FilterSettings, GnssNoise, _smooth, navigate_aided
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.filter_kernel import (
    MISALIGNED,
    _levelling_mix,
    _second_order,
    _system,
    _transition,
)
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping
from ins_sim.sensors.gnss import GnssSettings
from ins_sim.sensors.presets import PRESETS

NOISE = GnssNoise(2.1, 3.6, 0.05)
pytestmark = pytest.mark.xdist_group("filter")
"""One worker for the filter's tests: its compiled loop is compiled once (about 20 s cold)."""
NO_FIXES = pd.DataFrame({c: np.zeros(0) for c in ("t_s", "lat_deg", "lon_deg", "alt_m")})


@pytest.mark.parametrize("preset", ["navigation", "tactical"])
def test_fine_alignment_heading_sigma_is_the_closed_form(preset):
    """At rest, level and heading 30 deg West of North at 55.7 deg: after 180 s the filter's
    heading sigma is that of the analytic alignment (docs/studies/alignment.md): an East gyro
    bias d gives d/(u cos phi), the white rate noise's mean over T gives N/sqrt(T)/(u cos
    phi), an East accelerometer bias b gives b tan(phi)/g; the turn-on biases are isotropic,
    so their East components have the preset's sigma."""
    lat_deg, alt_m, align_s = 55.7, 150.0, 180.0
    sheet = PRESETS[preset]["errors"]
    keys = ("gyro_turn_on_bias_dph", "gyro_arw_dprh", "accel_turn_on_bias_mps2")
    errors = errors_from_mapping({k: sheet[k] for k in keys}, "test")
    log, _ = stationary(lat_deg, alt_m, 30.0, 0.0, 0.0, align_s + 1.0)
    result = navigate_aided(
        corrupt_log(log, errors, 5),
        StartPoint(lat_deg, 37.6, alt_m),
        NavigatorConfig(method="precise", align_s=align_s),
        NO_FIXES,
        FilterSettings(errors, NOISE),
    )
    row = result.sigma.iloc[int(np.argmin(np.abs(result.sigma["t_s"] - align_s)))]
    lat = math.radians(lat_deg)
    u_north = EARTH_RATE_RADPS * math.cos(lat)
    d = math.radians(sheet["gyro_turn_on_bias_dph"][0]) / 3600.0
    n = math.radians(sheet["gyro_arw_dprh"][0]) / 60.0
    b = sheet["accel_turn_on_bias_mps2"][0]
    g = helmert_g(lat, alt_m)
    closed_rad = math.sqrt((d**2 + n**2 / align_s) / u_north**2 + (b * math.tan(lat) / g) ** 2)
    assert row["sigma_psi_arcmin"] == pytest.approx(math.degrees(closed_rad) * 60.0, rel=0.05)
    updates = result.updates
    during = updates["t_s"] <= align_s
    assert set(updates["kind"][during]) == {"zero_rate", "level"}
    # after the alignment the aircraft still stands: zero-velocity updates
    assert set(updates["kind"][~during]) == {"zupt"}
    assert not updates["gated"].any()


def test_the_gate_rejects_the_injected_outliers():
    """The GNSS simulation draws each term from its own stream, so the same seed without
    outliers gives the same fixes but for the outliers: those are the fixes that differ."""
    log, truth = flight(240.0)
    clean = simulate(truth, log, GnssSettings(), 7)
    dirty = simulate(truth, log, GnssSettings(outlier_rate=0.05, outlier_m=50.0), 7)
    injected = ~np.isclose(clean["lat_deg"], dirty["lat_deg"], rtol=0, atol=1e-9) | ~np.isclose(
        clean["alt_m"], dirty["alt_m"], rtol=0, atol=1e-6
    )
    assert injected.sum() >= 5
    result = navigate_aided(
        corrupt_log(log, ERRORS, 7),
        START,
        CONFIG,
        dirty,
        FilterSettings(ERRORS, NOISE),
        truth=truth,
    )
    gnss = result.updates[result.updates["kind"] == "gnss"]
    tags = np.round(dirty["t_s"].to_numpy(), 4)
    gated = set(np.round(gnss["t_s"][gnss["gated"]].to_numpy(), 4))
    start_s = result.navigation.frame["t_s"].iloc[0]
    expected = {t for t in tags[injected] if t > start_s}  # fixes up to the start are unused
    assert gated == expected


def test_the_turns_reveal_the_gyro_scale_factor():
    """A 3000 ppm scale factor of the vertical gyro (prior sigma 3000 ppm, the others none):
    the S-turns' 3 deg/s make it a heading drift of 32 deg/h while turning, which the fixes'
    velocity sees; after 600 s the estimate lies within 3 sigma of the value the log holds
    and its sigma has shrunk below a fifth of the prior, the other axes untouched."""
    true_ppm = 3000.0
    errors = replace(ERRORS, gyro_scale_factor_ppm=(0.0, 0.0, true_ppm))
    log, truth = flight(600.0)
    result = navigate_aided(
        corrupt_log(log, errors, 8),
        START,
        CONFIG,
        simulate(truth, log, GnssSettings(), 9),
        FilterSettings(errors, NOISE),
        truth=truth,
    )
    last = result.biases.iloc[-1]
    estimate, sigma = last["gyro_scale_factor_z3_ppm"], last["sigma_gyro_scale_factor_z3_ppm"]
    assert abs(estimate - true_ppm) < 3.0 * sigma, (estimate, sigma)
    assert sigma < true_ppm / 5.0, sigma
    for column in ("gyro_scale_factor_z1_ppm", "accel_scale_factor_z3_ppm"):
        assert last[column] == 0.0 and last["sigma_" + column] == 0.0


@pytest.mark.parametrize(("calibration", "bound"), [(False, 1e-5), (True, 1e-4)])
def test_discretisation_through_a_60_s_outage(calibration, bound):
    """Sixty 1 s steps of Phi = E + F h + F^2 h^2/2, Qd to the same order, against Van
    Loan's exact exp([[-F, Qc], [0, F^T]] T) over T = 60 s, for the error model of a cruise
    at 60 m/s with a 0.5 g turn's specific force and rate and the Gauss-Markov biases: every
    navigation sigma within 1e-5 (2.8e-6 measured); with the scale factors and misalignments
    too (prior 3e-4 each), whose third-order paths to the position the series leaves out,
    within 1e-4 (2.4e-5 measured)."""
    nx = 39 if calibration else 21
    F = np.empty((nx, nx))
    Qc = np.empty((nx, nx))
    C = np.eye(3)
    fn = np.array([4.9, 0.0, 9.81])
    noise = np.array([[1e-5] * 3, [3e-4] * 3, [0.0] * 3, [0.0] * 3])
    gm = np.array([2e-6] * 3)
    tau = np.array([300.0] * 3)
    _system(
        F,
        Qc,
        math.radians(55.7),
        1000.0,
        0.0,
        60.0,
        0.0,
        C,
        fn,
        9.81,
        noise,
        gm,
        gm * 1e3,
        tau,
        tau,
        np.array([0.0, 0.0, 0.05]),
        np.array([0.0, 0.0, 9.81]),
        15,
        18,
        21 if calibration else -1,
        27 if calibration else -1,
    )
    P0 = (
        np.diag(
            [0.3] * 3
            + [0.02] * 3
            + [3e-4] * 3
            + [5e-6] * 3
            + [1e-2] * 3
            + [2e-6] * 3
            + [2e-3] * 3
            + [3e-4] * (18 if calibration else 0)
        )
        ** 2
    )
    Phi = np.empty((nx, nx))
    Qd = np.empty((nx, nx))
    _transition(F, Qc, 1.0, Phi, Qd, np.empty((nx, nx)), np.empty((nx, nx)))
    P = P0.copy()
    for _ in range(60):
        P = Phi @ P @ Phi.T + Qd
    T = 60.0
    block = np.zeros((2 * nx, 2 * nx))
    block[:nx, :nx] = -F
    block[:nx, nx:] = Qc
    block[nx:, nx:] = F.T
    E = expm(block * T)
    Phi_exact = E[nx:, nx:].T
    Qd_exact = Phi_exact @ E[:nx, nx:]
    P_exact = Phi_exact @ P0 @ Phi_exact.T + Qd_exact
    sigma = np.sqrt(np.diag(P)[:9])
    sigma_exact = np.sqrt(np.diag(P_exact)[:9])
    assert sigma_exact[0] > 10 * 0.3  # the outage has grown the position error
    assert np.max(np.abs(sigma / sigma_exact - 1.0)) < bound


def test_the_levelling_mix_is_the_covariance_of_the_rotation_s_second_order_term():
    """The alignment's levelling sees the up axis's displacement under the attitude error's
    rotation, which for a rotation vector phi is phi x e_up only to first order: with a
    heading error of 7.5 deg and tilts of 3.4', drawn from P, the tilts implied by the exact
    displacement (scipy's rotations) differ from phi's own by a residual whose covariance is
    what _levelling_mix adds, within 2 % (0.6 % found with 2 million draws)."""
    P = np.zeros((9, 9))
    sigma = np.array([1e-3, 0.8e-3, 0.131])
    corr = np.array([[1.0, 0.3, 0.2], [0.3, 1.0, -0.1], [0.2, -0.1, 1.0]])
    P[6:9, 6:9] = corr * np.outer(sigma, sigma)
    added = P.copy()
    _levelling_mix(added)
    added -= P
    phi = np.random.default_rng(5).multivariate_normal(np.zeros(3), P[6:9, 6:9], 400_000)
    up = Rotation.from_rotvec(phi).apply([0.0, 0.0, 1.0])
    # phi x e_up = (phi_N, -phi_E, 0): the tilts (a, b) of a displacement d are (-d_N, d_E)
    residual = np.stack([-up[:, 1], up[:, 0]], -1) - phi[:, :2]
    # the second moment, the mean square error the filter's covariance stands for (the
    # residual's mean, (1/2) R90 P_hc, is not zero)
    second = residual.T @ residual / len(residual)
    np.testing.assert_allclose(second, added[6:8, 6:8], rtol=0.02, atol=1e-14)
    assert not added[8].any() and not added[:6].any()


def test_a_scale_factor_or_misalignment_acts_as_a_bias_times_the_rate():
    """A scale-factor error s_j of axis j shifts the increment as a bias s_j y_j would, a
    misalignment M[i, j] as a bias of axis i of M[i, j] y_j (sensors.error_model): their
    columns of F are the bias columns times the interval's mean rate or specific force."""
    nx = 33
    F = np.empty((nx, nx))
    Qc = np.empty((nx, nx))
    C = np.array([[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])
    wb = np.array([0.01, -0.02, 0.05])
    fb = np.array([0.3, 4.9, 9.5])
    noise = np.zeros((4, 3))
    no_markov = np.zeros(3)
    args = (math.radians(55.7), 1000.0, 10.0, 60.0, 1.0, C, C @ fb, 9.81, noise, no_markov)
    _system(F, Qc, *args, no_markov, np.ones(3), np.ones(3), wb, fb, -1, -1, 15, 21)
    for j in range(3):
        np.testing.assert_allclose(F[:, 15 + j], F[:, 9 + j] * wb[j], rtol=1e-15)
        np.testing.assert_allclose(F[:, 18 + j], F[:, 12 + j] * fb[j], rtol=1e-15)
    for p, (i, j) in enumerate(MISALIGNED):
        np.testing.assert_allclose(F[:, 21 + p], F[:, 9 + i] * wb[j], rtol=1e-15)
        np.testing.assert_allclose(F[:, 27 + p], F[:, 12 + i] * fb[j], rtol=1e-15)


def test_settings_are_recorded_and_checked():
    settings = FilterSettings(ERRORS, GnssNoise(2.0, 3.0, 0.1, lever_arm_m=(1, 2, 3)), smooth=True)
    recorded = json.loads(json.dumps(settings.settings()))
    assert recorded["gnss"]["lever_arm_m"] == [1.0, 2.0, 3.0]
    assert recorded["smooth"] is True
    with pytest.raises(InputError, match="sigma_h_m"):
        GnssNoise(0.0, 3.0, 0.1)
    with pytest.raises(InputError, match="latency_s"):
        GnssNoise(2.0, 3.0, 0.1, latency_s=-1.0)


def test_bad_inputs_are_one_line_errors():
    log, truth = flight(240.0)
    fixes = simulate(truth, log, GnssSettings(), 1)
    settings = FilterSettings(ERRORS, NOISE)
    backwards = fixes.iloc[::-1].reset_index(drop=True)
    with pytest.raises(InputError, match="increasing time"):
        navigate_aided(log, START, CONFIG, backwards, settings, truth=truth)
    baro = NavigatorConfig(method="precise", init="truth", align_s=1.0, vertical="baro2")
    with pytest.raises(InputError, match="altimeter heights at all"):
        navigate_aided(log, START, baro, fixes, settings, truth=truth)


def test_the_smoother_s_recursion_is_the_textbook_rts():
    """nav.aided._smooth, which solves only the gain rows of states that move or take noise
    (a random constant's row is the unit row: Phi A = I - Qd Ppred^-1), against the RTS
    recursion with every gain A_k = P_k Phi^T Ppred^-1 from an explicit inverse, on a random
    system of 12 states, 5 of them random constants and one a random walk; Ppred = Phi P
    Phi^T + Qd exactly as the filter's propagation makes it."""
    rng = np.random.default_rng(3)
    nx, m, constants = 12, 40, [2, 5, 6, 9, 11]
    moving = [i for i in range(nx) if i not in constants]
    P, Ppred, Phi = np.empty((3, m, nx, nx))
    x, xp, xr = rng.normal(size=(3, m, nx))
    for k in range(m):
        Phi[k] = np.eye(nx)
        Phi[k][np.ix_(moving, range(nx))] += 0.1 * rng.normal(size=(len(moving), nx))
        Phi[k][3] = np.eye(nx)[3]  # carried unchanged, but noise reaches it (a random walk)
        G = rng.normal(size=(nx, nx))
        P[k] = G @ G.T + np.eye(nx)
        if k > 0:
            N = rng.normal(size=(len(moving), len(moving)))
            Qd = np.zeros((nx, nx))
            Qd[np.ix_(moving, moving)] = 0.1 * N @ N.T
            Ppred[k] = Phi[k] @ P[k - 1] @ Phi[k].T + Qd
            Ppred[k][constants, constants] = P[k - 1][constants, constants]  # bit for bit
    s, Ps = _smooth(P, Ppred, Phi, x, xp, xr)
    s_ref, Ps_ref = np.empty((m, nx)), np.empty((m, nx, nx))
    s_ref[-1], Ps_ref[-1] = xr[-1], P[-1]
    for k in range(m - 2, -1, -1):
        A = P[k] @ Phi[k + 1].T @ np.linalg.inv(Ppred[k + 1])
        s_ref[k] = xr[k] + A @ (s_ref[k + 1] + x[k + 1] - xp[k + 1])
        Ps_ref[k] = P[k] + A @ (Ps_ref[k + 1] - Ppred[k + 1]) @ A.T
    np.testing.assert_allclose(s, s_ref, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(Ps, Ps_ref, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("heading_sigma_rad", [0.131, 0.02])
def test_the_second_order_covariance_is_that_of_the_exact_term(heading_sigma_rad):
    """filter_kernel._second_order against 400 000 rotation vectors drawn from its P (the
    tilts 3' each, correlated with the heading): the sample covariance of the second-order
    term (1/2) phi x (phi x w) of the computed force exp(-[phi x]) f, written as cross
    products, within 3 % of the formula; and the exact term exp(-[phi x]) w - w + phi x w of
    scipy's rotations, whose third-order rest is small at these angles, within 5 %."""
    rng = np.random.default_rng(11)
    tilt = 3.0 / 3437.75
    sd = np.array([tilt, tilt, heading_sigma_rad])
    rho = np.array([[1.0, 0.3, 0.2], [0.3, 1.0, -0.4], [0.2, -0.4, 1.0]])
    M = rho * np.outer(sd, sd)
    P = np.zeros((9, 9))
    P[6:9, 6:9] = M
    w = np.array([0.4, 2.5, 9.81])  # a run-up's force and gravity over 1 s, m/s
    q2 = np.empty((3, 3))
    _second_order(P, w, q2)
    phi = rng.multivariate_normal(np.zeros(3), M, size=400_000)
    term = 0.5 * np.cross(phi, np.cross(phi, w))
    np.testing.assert_allclose(np.cov(term.T), q2, rtol=0.03, atol=0.03 * np.abs(q2).max())
    exact = Rotation.from_rotvec(-phi).apply(w) - w + np.cross(phi, w)
    np.testing.assert_allclose(np.cov(exact.T), q2, rtol=0.05, atol=0.05 * np.abs(q2).max())
