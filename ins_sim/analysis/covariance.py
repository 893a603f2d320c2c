"""The covariance the Monte Carlo should match: the manual's navigator linearised about the
true trajectory, driven by the sensor-error model's statistics, as a discrete recursion over
the log's samples (docs/montecarlo.md has the derivation).

Error state (geographic axes East, North, Up; "computed minus true"):

    alpha   attitude error, L' = L (E + hat(alpha)) (alpha = L^T beta, beta of the attitude
            study's Poisson equation), rad
    dV      velocity error, m/s;  dphi, dlambda (rad), dh (m) position error
    c       the baro3 loop's bias estimate, m/s^2 (zero in the other modes)

then the sensor states of the active terms, instrument axes: turn-on biases (constant),
Gauss-Markov biases and bias random walks (state at the sample times), gyros in rad/s,
accelerometers in m/s^2. With the true L, V, phi, h along truth.csv, f_x = L^T f_z, the frame
rate w_x = Omega_x + u_x (eq. 3.6) and the manual's hat (eq. 3.4):

    alpha' = hat(w_x) alpha - dw_x + L^T nu                       (the Poisson equation)
    dV'    = hat(Omega_x + 2 u_x) dV - hat(V) (dOmega_x + 2 du_x) + dg + hat(f_x) alpha
             + L^T df                                               (eq. 3.14 linearised)
    dphi'  = d(V2/(R_N + h)), dlambda' = d(V1/((R_E + h) cos phi)), dh' = dV3   (eq. 3.15)

with nu, df the gyro and accelerometer errors of the sample (error_model). Each log sample is
one explicit Euler step of the navigator (appendix B), so the recursion is x_{i+1} = Phi_i x_i
+ B_i z_i + d_i with Phi_i = E + F_i dt_i on the navigation block, the Markov and random-walk
states advanced by their exact pairs (error_model.markov_coefficients, walk_coefficients), z_i
standard normals, d_i the fixed terms (bias, scale factor, misalignment, altimeter bias):
P_{i+1} = Phi_i P_i Phi_i^T + B_i B_i^T, m_{i+1} = Phi_i m_i + d_i. During the alignment the
navigation slots of alpha and dV hold the mean gyro and accelerometer errors of the interval
(drive E/n_align instead of dt L^T); at its end they become the alignment's errors
(alignment_map). The step matrices are built with numpy, CHUNK samples at a time; only the
recursion is compiled.
"""

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ins_sim import constants as c
from ins_sim.constants import ARCMIN_RAD, DEG_RAD, EARTH_RATE_RADPS, HOUR_S, PPM, SQRT_HOUR_S
from ins_sim.nav.attitude import frame_matrices
from ins_sim.nav.earth import earth_rate_enu_radps, radii_m, transport_rate_enu_radps
from ins_sim.nav.vertical import loop_gains
from ins_sim.sensors.error_model import markov_coefficients, walk_coefficients

N_NAV = 10
"""alpha (3), dV (3), dphi, dlambda, dh, c."""
OUTPUTS = (
    "north_m",
    "east_m",
    "up_m",
    "v_east_mps",
    "v_north_mps",
    "v_up_mps",
    "psi_arcmin",
    "theta_arcmin",
    "gamma_arcmin",
)
"""The errors of errors.csv the model gives (linear in the state); horizontal_m and
velocity_mps are lengths, not linear, and have no model column."""
GROUPS = ("gyro turn-on", "accel turn-on", "gyro markov", "accel markov", "gyro walk", "accel walk")
CHUNK = 8192
"""Samples whose step matrices are built at once."""


def hat(w):
    """The manual's skew matrices (eq. 3.4) of vectors w (..., 3): hat(w) v = v x w."""
    w = np.asarray(w, dtype=float)
    out = np.zeros(w.shape + (3,))
    out[..., 0, 1], out[..., 0, 2] = w[..., 2], -w[..., 1]
    out[..., 1, 0], out[..., 1, 2] = -w[..., 2], w[..., 0]
    out[..., 2, 0], out[..., 2, 1] = w[..., 1], -w[..., 0]
    return out


def navigation_jacobian(lat_rad, alt_m, v_enu_mps, f_enu_mps2, gains=(0.0, 0.0, 0.0)):
    """F (n, N_NAV, N_NAV): the continuous error dynamics of the module's docstring at the
    true states (lat_rad, alt_m (n,), v_enu_mps, f_enu_mps2 (n, 3) in geographic axes), with
    the vertical loop's gains (k1, k2, k3) (zeros: the free channel)."""
    lat = np.asarray(lat_rad, dtype=float)
    alt = np.asarray(alt_m, dtype=float)
    v = np.asarray(v_enu_mps, dtype=float)
    a, e2, u = c.WGS84_A_M, c.WGS84_E2, EARTH_RATE_RADPS
    s, co = np.sin(lat), np.cos(lat)
    t = s / co
    w2 = 1.0 - e2 * s * s
    r_e, r_n = radii_m(lat)
    dr_e = a * e2 * s * co / w2**1.5  # d R_E / d phi
    dr_n = 3.0 * a * (1.0 - e2) * e2 * s * co / w2**2.5  # d R_N / d phi
    re, rn = r_e + alt, r_n + alt
    ve, vn = v[:, 0], v[:, 1]
    n = len(lat)
    omega = transport_rate_enu_radps(lat, alt, v)  # eq. 3.6
    earth = earth_rate_enu_radps(lat, u)
    d_omega_v = np.zeros((n, 3, 3))  # d Omega_x / d (V_E, V_N, V_U)
    d_omega_v[:, 0, 1] = -1.0 / rn
    d_omega_v[:, 1, 0] = 1.0 / re
    d_omega_v[:, 2, 0] = t / re
    d_omega_p = np.zeros((n, 3, 3))  # d Omega_x / d (phi, lambda, h)
    d_omega_p[:, 0, 0] = vn * dr_n / rn**2
    d_omega_p[:, 0, 2] = vn / rn**2
    d_omega_p[:, 1, 0] = -ve * dr_e / re**2
    d_omega_p[:, 1, 2] = -ve / re**2
    d_omega_p[:, 2, 0] = ve / (co * co * re) - ve * t * dr_e / re**2
    d_omega_p[:, 2, 2] = -ve * t / re**2
    d_earth_p = np.zeros((n, 3, 3))  # d u_x / d phi
    d_earth_p[:, 1, 0] = -u * s
    d_earth_p[:, 2, 0] = u * co
    hat_v = hat(v)
    F = np.zeros((n, N_NAV, N_NAV))
    F[:, 0:3, 0:3] = hat(omega + earth)
    F[:, 0:3, 3:6] = -d_omega_v
    F[:, 0:3, 6:9] = -(d_omega_p + d_earth_p)
    F[:, 3:6, 0:3] = hat(f_enu_mps2)
    F[:, 3:6, 3:6] = hat(omega + 2.0 * earth) - hat_v @ d_omega_v
    F[:, 3:6, 6:9] = -hat_v @ (d_omega_p + 2.0 * d_earth_p)
    # gravity of eq. 2.1 along -x3: d g_up / d phi, d g_up / d h
    F[:, 5, 6] -= c.HELMERT_GE_MPS2 * (
        c.HELMERT_BETA1 * np.sin(2.0 * lat) - 2.0 * c.HELMERT_BETA2 * np.sin(4.0 * lat)
    )
    F[:, 5, 8] += 2.0 * c.HELMERT_GE_MPS2 / a
    # position, eq. 3.15
    F[:, 6, 4] = 1.0 / rn
    F[:, 6, 6] = -vn * dr_n / rn**2
    F[:, 6, 8] = -vn / rn**2
    F[:, 7, 3] = 1.0 / (re * co)
    F[:, 7, 6] = -ve * (dr_e * co - re * s) / (re * co) ** 2
    F[:, 7, 8] = -ve / (re * re * co)
    F[:, 8, 5] = 1.0
    # the baro loops: h' -= k1 e, V3' -= k2 e + c, c' = k3 e, e = dh (the altimeter apart)
    k1, k2, k3 = gains
    F[:, 8, 8] -= k1
    F[:, 5, 8] -= k2
    F[:, 5, 9] -= 1.0 if (k1 or k2) else 0.0
    F[:, 9, 8] += k3
    return F


def angle_jacobian(L):
    """(n, 3, 3): d(psi, theta, gamma)/d(alpha) for L' = L (E + hat(alpha)), L (n, 3, 3), by
    the chain rule on eq. 2.3: psi = atan2(-L21, L22), theta = atan2(L23, sqrt(L13^2 +
    L33^2)), gamma = atan2(-L13, L33)."""
    L = np.asarray(L, dtype=float)
    out = np.empty(L.shape)
    for k in range(3):
        d = L @ hat(np.eye(3)[k])
        out[:, 0, k] = (L[:, 1, 0] * d[:, 1, 1] - L[:, 1, 1] * d[:, 1, 0]) / (
            L[:, 1, 0] ** 2 + L[:, 1, 1] ** 2
        )
        level = np.hypot(L[:, 0, 2], L[:, 2, 2])
        d_level = (L[:, 0, 2] * d[:, 0, 2] + L[:, 2, 2] * d[:, 2, 2]) / level
        out[:, 1, k] = (level * d[:, 1, 2] - L[:, 1, 2] * d_level) / (level**2 + L[:, 1, 2] ** 2)
        out[:, 2, k] = (L[:, 0, 2] * d[:, 2, 2] - L[:, 2, 2] * d[:, 0, 2]) / (
            L[:, 0, 2] ** 2 + L[:, 2, 2] ** 2
        )
    return out


def alignment_map(lt, lat_rad, g_mps2):
    """(3, 6): alpha after the alignment (eqs. 3.1-3.3 linearised) from the interval's mean
    gyro error (rad/s) and mean accelerometer error (m/s^2), instrument axes, with
    lt = L^T (3, 3) at rest: alpha1 = df_N/g, alpha2 = -df_E/g,
    alpha3 = dw_E/(u cos phi) - df_E tan(phi)/g, df_x = L^T df, dw_x = L^T dw
    (studies/alignment.py's table is the level aircraft heading North)."""
    M = np.zeros((3, 6))
    M[0, 3:6] = lt[1] / g_mps2
    M[1, 3:6] = -lt[0] / g_mps2
    M[2, 3:6] = -math.tan(lat_rad) * lt[0] / g_mps2
    M[2, 0:3] = lt[0] / (EARTH_RATE_RADPS * math.cos(lat_rad))
    return M


@njit(cache=True)
def _recurse(phi, bmat, dvec, P, m, first, rows, where, out_P, out_m):
    """Steps of one chunk: for each i, record (P, m) if sample first + i is the next of the
    sorted ``rows`` (where[0] its position), then P = Phi P Phi^T + B B^T and
    m = Phi m + d. Phi's zeros are skipped."""
    n = P.shape[0]
    tmp = np.empty((n, n))
    for i in range(phi.shape[0]):
        k = where[0]
        if k < rows.shape[0] and rows[k] == first + i:
            out_P[k] = P
            out_m[k] = m
            where[0] = k + 1
        f = phi[i]
        b = bmat[i]
        tmp[:, :] = 0.0
        for r in range(n):
            for j in range(n):
                x = f[r, j]
                if x != 0.0:
                    for q in range(n):
                        tmp[r, q] += x * P[j, q]
        for r in range(n):
            for q in range(n):
                acc = 0.0
                for z in range(b.shape[1]):
                    acc += b[r, z] * b[q, z]
                P[r, q] = acc
        for q in range(n):
            for j in range(n):
                x = f[q, j]
                if x != 0.0:
                    for r in range(n):
                        P[r, q] += tmp[r, j] * x
        m_new = dvec[i].copy()
        for r in range(n):
            for j in range(n):
                m_new[r] += f[r, j] * m[j]
        m[:] = m_new


@dataclass(frozen=True)
class Model:
    """The model along the grid: mean (G, 9) and standard deviation (G, 9) of OUTPUTS (the
    mean: the fixed sensor terms alone), and the names of the sensor groups it carried."""

    mean: np.ndarray
    std: np.ndarray
    groups: tuple


def _units(errors):
    """The settings in rad/s (gyros) and m/s^2 (accelerometers) per group."""
    e = errors
    a = np.asarray
    gyro = DEG_RAD / HOUR_S
    return {
        "gyro bias": a(e.gyro_bias_dph) * gyro,
        "gyro turn-on": a(e.gyro_turn_on_bias_dph) * gyro,
        "gyro coupling": np.diag(a(e.gyro_scale_factor_ppm) * PPM) + a(e.gyro_misalignment_rad),
        "gyro white": a(e.gyro_arw_dprh) * DEG_RAD / SQRT_HOUR_S,
        "gyro markov": (a(e.gyro_bias_instability_dph) * gyro, a(e.gyro_bias_time_s)),
        "gyro walk": a(e.gyro_rrw_dphrh) * DEG_RAD / (HOUR_S * SQRT_HOUR_S),
        "accel bias": a(e.accel_bias_mps2),
        "accel turn-on": a(e.accel_turn_on_bias_mps2),
        "accel coupling": np.diag(a(e.accel_scale_factor_ppm) * PPM) + a(e.accel_misalignment_rad),
        "accel white": a(e.accel_vrw_mpsrh) / SQRT_HOUR_S,
        "accel markov": (a(e.accel_bias_instability_mps2), a(e.accel_bias_time_s)),
        "accel walk": a(e.accel_rrw_mps2rh) / SQRT_HOUR_S,
    }


@dataclass(frozen=True)
class Layout:
    """Where the active sensor groups sit in the state and their per-axis numbers:
    offsets {group: first state}, coefficients {group: (phi, A, c11, c21, c22) arrays (3,)},
    white {"gyro", "accel": sigma per sample (3,)}, n_states, n_noise."""

    offsets: dict
    coefficients: dict
    sigma0: dict
    white: dict
    n_states: int
    n_noise: int


def layout_of(u, dt_s):
    """The Layout of the settings ``u`` (_units) for samples of dt_s."""
    offsets, coefficients, sigma0 = {}, {}, {}
    n_states, n_noise = N_NAV, 1
    white = {s: u[f"{s} white"] / math.sqrt(dt_s) for s in ("gyro", "accel")}
    n_noise += sum(int(np.count_nonzero(w)) for w in white.values())
    for name in GROUPS:
        kind = name.split()[1]
        if kind == "turn-on":
            if not np.any(u[name]):
                continue
            sigma0[name] = u[name]
        elif kind == "markov":
            sigma, time_s = u[name]
            if not np.any(sigma):
                continue
            coefficients[name] = markov_coefficients(sigma, time_s, dt_s)
            sigma0[name] = sigma
            n_noise += 6
        else:
            if not np.any(u[name]):
                continue
            coefficients[name] = walk_coefficients(u[name], dt_s)
            n_noise += 6
        offsets[name] = n_states
        n_states += 3
    return Layout(offsets, coefficients, sigma0, white, n_states, n_noise)


def step_matrices(lay, drive, fixed_gyro, fixed_accel):
    """(Phi, B, d) of a chunk of c samples of the sensor part: ``drive`` (c, 3, 3) maps an
    instrument-axis error to its slot (dt L^T in navigation, E/n_align in the alignment);
    fixed_gyro, fixed_accel (c, 3) the fixed terms. The navigation block of Phi is E here."""
    c_ = drive.shape[0]
    n = lay.n_states
    phi = np.zeros((c_, n, n))
    phi[:, np.arange(n), np.arange(n)] = 1.0
    bmat = np.zeros((c_, n, lay.n_noise))
    d = np.zeros((c_, n))
    d[:, 0:3] = np.einsum("cij,cj->ci", drive, fixed_gyro)
    d[:, 3:6] = np.einsum("cij,cj->ci", drive, fixed_accel)
    col = 0
    for target, sensor in ((0, "gyro"), (3, "accel")):
        for j in np.flatnonzero(lay.white[sensor]):
            bmat[:, target : target + 3, col] = drive[:, :, j] * lay.white[sensor][j]
            col += 1
    for name, off in lay.offsets.items():
        target = 0 if name.startswith("gyro") else 3
        states = slice(off, off + 3)
        if name not in lay.coefficients:  # a turn-on bias: constant, drives like a bias
            phi[:, target : target + 3, states] = drive
            continue
        p, gain, c11, c21, c22 = lay.coefficients[name]
        phi[:, target : target + 3, states] = drive * gain
        phi[:, np.arange(off, off + 3), np.arange(off, off + 3)] = p
        for j in range(3):
            bmat[:, target : target + 3, col] = drive[:, :, j] * c21[j]
            bmat[:, off + j, col] = c11[j]
            bmat[:, target : target + 3, col + 1] = drive[:, :, j] * c22[j]
            col += 2
    return phi, bmat, d


def covariance_model(
    log,
    truth_rows,
    align_s,
    rate_hz,
    errors,
    grid,
    vertical="free",
    baro_bias_m=0.0,
    baro_noise_m=0.0,
    baro_time_s=c.BARO_LOOP_TIME_S,
):
    """Mean and standard deviation of the navigator's errors that the sensor errors cause.

    Parameters
    ----------
    log : files.imu_log.ImuLog
        The ideal log (deg/s, m/s^2, instrument axes).
    truth_rows : DataFrame
        Truth (tables.NAV_COLUMNS) at every sample time of the log.
    align_s, rate_hz : float
        The alignment interval (s) and the log's rate (Hz).
    errors : sensors.error_model.SensorErrors
        The settings; quantisation is left out (its angle error stays within q/2).
    grid : (G,) int array
        Navigation rows (0 = the first sample after the alignment) to report.
    vertical, baro_bias_m, baro_noise_m, baro_time_s
        The vertical mode and its altimeter (bias m, white noise sigma per sample m, loop
        time constant s).

    Returns
    -------
    Model
    """
    from ins_sim.nav.navigator import alignment_samples

    n_align = alignment_samples(align_s, rate_hz)
    t_s = np.asarray(log.t_s, dtype=float)
    n = len(t_s)
    dt_mean_s = float(t_s[-1] - t_s[0]) / (n - 1)
    dt_s = np.append(np.diff(t_s), dt_mean_s)
    L = frame_matrices(truth_rows)
    lt = np.ascontiguousarray(np.transpose(L, (0, 2, 1)))
    f_z = np.asarray(log.f_mps2, dtype=float)
    omega_z = np.radians(np.asarray(log.omega_dps, dtype=float))
    u = _units(errors)
    fixed_gyro = u["gyro bias"] + np.einsum("ij,nj->ni", u["gyro coupling"], omega_z)
    fixed_accel = u["accel bias"] + np.einsum("ij,nj->ni", u["accel coupling"], f_z)
    lay = layout_of(u, dt_mean_s)
    lat = np.radians(truth_rows["lat_deg"].to_numpy(dtype=float))
    alt = truth_rows["alt_m"].to_numpy(dtype=float)
    v = truth_rows[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy(dtype=float)
    gains = loop_gains(vertical, baro_time_s)
    P = np.zeros((lay.n_states, lay.n_states))
    for name, sigma in lay.sigma0.items():  # turn-on biases; Markov biases in their steady law
        off = lay.offsets[name]
        P[np.arange(off, off + 3), np.arange(off, off + 3)] = sigma**2
    m = np.zeros(lay.n_states)
    rows = n_align + np.asarray(grid, dtype=np.int64)
    out_P = np.zeros((len(rows), lay.n_states, lay.n_states))
    out_m = np.zeros((len(rows), lay.n_states))
    where = np.zeros(1, dtype=np.int64)
    starts = list(range(0, n_align, CHUNK)) + list(range(n_align, n - 1, CHUNK))
    for first in starts:
        last = min(first + CHUNK, n_align if first < n_align else n - 1)
        if first == n_align:  # the alignment's end: mean errors become its attitude error
            T = np.eye(lay.n_states)
            T[:N_NAV, :N_NAV] = 0.0
            g_align = float(np.linalg.norm(f_z[:n_align].mean(axis=0)))
            T[0:3, 0:6] = alignment_map(lt[n_align], lat[n_align], g_align)
            P, m = T @ P @ T.T, T @ m
        span = slice(first, last)
        if first < n_align:
            drive = np.broadcast_to(np.eye(3) / n_align, (last - first, 3, 3))
        else:
            drive = dt_s[span, None, None] * lt[span]
        phi, bmat, d = step_matrices(lay, drive, fixed_gyro[span], fixed_accel[span])
        if first >= n_align:
            f_enu = np.einsum("nij,nj->ni", lt[span], f_z[span])
            F = navigation_jacobian(lat[span], alt[span], v[span], f_enu, gains)
            phi[:, :N_NAV, :N_NAV] += F * dt_s[span, None, None]
            if gains[0] or gains[1]:
                k1, k2, k3 = gains
                step = dt_s[span]
                d[:, 8] += k1 * step * baro_bias_m
                d[:, 5] += k2 * step * baro_bias_m
                d[:, 9] -= k3 * step * baro_bias_m
                bmat[:, 8, -1] = k1 * step * baro_noise_m
                bmat[:, 5, -1] = k2 * step * baro_noise_m
                bmat[:, 9, -1] = -k3 * step * baro_noise_m
        _recurse(phi, bmat, d, P, m, first, rows, where, out_P, out_m)
    if where[0] < len(rows) and rows[where[0]] == n - 1:
        out_P[where[0]], out_m[where[0]] = P, m
    return _at_grid(out_P, out_m, lt[rows], lat[rows], alt[rows], lay)


def _at_grid(out_P, out_m, lt, lat, alt, lay):
    """The Model of OUTPUTS from the states at the grid: metres North, East, Up on the
    ellipsoid ((R_N + h) dphi, (R_E + h) cos(phi) dlambda, dh), dV, and the angles' errors
    in arcmin (angle_jacobian)."""
    r_e, r_n = radii_m(lat)
    C = np.zeros((len(lat), 9, lay.n_states))
    C[:, 0, 6] = r_n + alt
    C[:, 1, 7] = (r_e + alt) * np.cos(lat)
    C[:, 2, 8] = 1.0
    C[:, 3:6, 3:6] = np.eye(3)
    C[:, 6:9, 0:3] = angle_jacobian(np.transpose(lt, (0, 2, 1))) / ARCMIN_RAD
    mean = np.einsum("gij,gj->gi", C, out_m)
    cov = C @ out_P @ np.transpose(C, (0, 2, 1))
    std = np.sqrt(np.maximum(np.diagonal(cov, axis1=1, axis2=2), 0.0))
    return Model(mean=mean, std=std, groups=tuple(lay.offsets))
