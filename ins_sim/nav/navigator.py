"""The strapdown navigator, method ``manual``: the manual's sections 3.3-3.4 (docs/algorithms.md).

State at t_i: A_z (instrument axes to the inertial frame, eq. 3.4), A_x (geographic axes,
eq. 3.5), Earth-relative velocity V in geographic axes (East, North, Up, m/s), geodetic
latitude and longitude (rad), ellipsoidal height (m). One explicit Euler step per log
sample (appendix B), every right-hand side taken at t_i with sample i:

    L       = A_z A_x^T
    Omega_x = (-V2/(R_N+h), V1/(R_E+h), V1 tan(phi)/(R_E+h))              (3.6), radii (3.7)
    V      += [hat(Omega_x + 2 u_x) V + g_x + L^T f_z] dt                 (3.14)
    phi    += V2/(R_N+h) dt,  lambda += V1/((R_E+h) cos phi) dt,  h += V3 dt (3.15)
    A_z     = exp(hat(omega_z) dt) A_z,  A_x = exp(hat(Omega_x + u_x) dt) A_x (3.12)

with A_z(0) = L(0) from the alignment, A_x(0) = E, V(0) = 0; with init truth (nav.start)
L(0), V(0) and the position are the truth's at the first navigation sample. ``navigate`` also
runs the method ``precise`` (nav.precise) from the same start.

Vertical modes (ins_sim.nav.vertical): ``free`` is the manual's channel above; ``baro2`` and
``baro3`` add an altimeter height h_a through e = h - h_a: h += (V3 - k1 e) dt,
V3 += (... - k2 e - c) dt, c += k3 e dt, with every term still taken at t_i.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd
from numba import njit

from ins_sim.constants import EARTH_RATE_RADPS, IMU_RATE_HZ
from ins_sim.exceptions import InputError, named
from ins_sim.files import checks
from ins_sim.files.tables import NAV_COLUMNS
from ins_sim.nav.alignment import Alignment, align, check_stationary
from ins_sim.nav.attitude import angles_of, copy_into, matmul_into, rotation_exp_into
from ins_sim.nav.config import Init, Method, NavigatorConfig
from ins_sim.nav.earth import gravity_enu_mps2, gravity_manual_mps2, radii_m
from ins_sim.nav.precise import run_precise_kernel
from ins_sim.nav.start import StartPoint, check_start, truth_start
from ins_sim.nav.vertical import loop_gains

N_STATE = 9
"""Numbers of the kernel's state per row: lat, lon (rad), h (m), V east, north, up (m/s),
psi, theta, gamma (rad), in the order of tables.NAV_COLUMNS after t_s."""


@njit(cache=True)
def _manual_kernel(
    omega_radps,
    f_mps2,
    dt_s,
    L0,
    lat0_rad,
    lon0_rad,
    alt0_m,
    v0_enu_mps,
    gravity_model,
    altimeter_m,
    k1,
    k2,
    k3,
    out,
):
    """Fill out[i] with the state at sample time i; sample i moves it from t_i to t_{i+1}.
    An empty altimeter_m is the free channel; else altimeter_m[i] is h_a at t_i."""
    a_z = np.empty((3, 3))
    copy_into(L0, a_z)
    a_x = np.zeros((3, 3))
    for r in range(3):
        a_x[r, r] = 1.0
    rot = np.empty((3, 3))
    tmp = np.empty((3, 3))
    L = np.empty((3, 3))
    lat, lon, alt = lat0_rad, lon0_rad, alt0_m
    v1, v2, v3 = v0_enu_mps[0], v0_enu_mps[1], v0_enu_mps[2]
    bias_estimate = 0.0
    aided = altimeter_m.shape[0] > 0
    u = EARTH_RATE_RADPS
    n = out.shape[0]
    for i in range(n):
        for r in range(3):
            for k in range(3):
                L[r, k] = a_z[r, 0] * a_x[k, 0] + a_z[r, 1] * a_x[k, 1] + a_z[r, 2] * a_x[k, 2]
        psi, theta, gamma = angles_of(L)
        out[i, 0] = lat
        out[i, 1] = lon
        out[i, 2] = alt
        out[i, 3] = v1
        out[i, 4] = v2
        out[i, 5] = v3
        out[i, 6] = psi
        out[i, 7] = theta
        out[i, 8] = gamma
        if i == n - 1:
            break
        dt = dt_s[i]
        r_east, r_north = radii_m(lat)
        cos_lat = np.cos(lat)
        sin_lat = np.sin(lat)
        # Omega_x, the transport rate of eq. 3.6, East, North, Up
        transport_e = -v2 / (r_north + alt)
        transport_n = v1 / (r_east + alt)
        transport_u = v1 * sin_lat / cos_lat / (r_east + alt)
        u2 = u * cos_lat
        u3 = u * sin_lat
        g1, g2, g3 = gravity_enu_mps2(gravity_model, lat, alt)
        f1, f2, f3 = f_mps2[i, 0], f_mps2[i, 1], f_mps2[i, 2]
        fx1 = L[0, 0] * f1 + L[1, 0] * f2 + L[2, 0] * f3
        fx2 = L[0, 1] * f1 + L[1, 1] * f2 + L[2, 1] * f3
        fx3 = L[0, 2] * f1 + L[1, 2] * f2 + L[2, 2] * f3
        w1 = transport_e
        w2 = transport_n + 2.0 * u2
        w3 = transport_u + 2.0 * u3
        # hat(w) V = V x w (eq. 3.4's sign)
        dv1 = v2 * w3 - v3 * w2 + g1 + fx1
        dv2 = v3 * w1 - v1 * w3 + g2 + fx2
        dv3 = v1 * w2 - v2 * w1 + g3 + fx3
        climb = v3
        if aided:
            e = alt - altimeter_m[i]
            climb = v3 - k1 * e
            dv3 = dv3 - k2 * e - bias_estimate
            bias_estimate += k3 * e * dt
        lat += v2 / (r_north + alt) * dt
        lon += v1 / ((r_east + alt) * cos_lat) * dt
        alt += climb * dt
        v1 += dv1 * dt
        v2 += dv2 * dt
        v3 += dv3 * dt
        rotation_exp_into(omega_radps[i, 0], omega_radps[i, 1], omega_radps[i, 2], dt, rot)
        matmul_into(rot, a_z, tmp)
        copy_into(tmp, a_z)
        rotation_exp_into(transport_e, transport_n + u2, transport_u + u3, dt, rot)
        matmul_into(rot, a_x, tmp)
        copy_into(tmp, a_x)


def run_kernel(
    omega_radps,
    f_mps2,
    dt_s,
    L0,
    lat0_rad,
    lon0_rad,
    alt0_m,
    gravity_model,
    altimeter_m=None,
    gains=(0.0, 0.0, 0.0),
    v0_enu_mps=(0.0, 0.0, 0.0),
    out=None,
):
    """Navigate n samples from the state (L0, position, V = v0_enu_mps) at the first one.

    omega_radps, f_mps2: (n, 3) in instrument axes; dt_s: (n,) with dt_s[i] = t_{i+1} - t_i
    (the last one unused); altimeter_m: None (free channel) or (n,) heights at the sample
    times, mixed in with gains (k1, k2, k3) of vertical.loop_gains; v0_enu_mps: the start
    velocity East, North, Up (m/s; zero after the alignment). Returns (n, N_STATE): the
    state at each sample time, in ``out`` if given (an (n, N_STATE) array or view).
    """
    out = np.empty((len(omega_radps), N_STATE)) if out is None else out
    altimeter = (
        np.empty(0) if altimeter_m is None else np.ascontiguousarray(altimeter_m, dtype=np.float64)
    )
    k1, k2, k3 = (float(k) for k in gains)
    _manual_kernel(
        np.ascontiguousarray(omega_radps, dtype=np.float64),
        np.ascontiguousarray(f_mps2, dtype=np.float64),
        np.ascontiguousarray(dt_s, dtype=np.float64),
        np.ascontiguousarray(L0, dtype=np.float64),
        float(lat0_rad),
        float(lon0_rad),
        float(alt0_m),
        np.asarray(v0_enu_mps, dtype=np.float64),
        int(gravity_model),
        altimeter,
        k1,
        k2,
        k3,
        out,
    )
    return out


@dataclass(frozen=True)
class Navigation:
    """A navigation result: the alignment (None when it started from the truth), the state at
    each sample time from the end of alignment on as a DataFrame of tables.NAV_COLUMNS, and the
    NavigatorConfig it ran with (its align_s the interval used)."""

    alignment: Alignment | None
    frame: pd.DataFrame
    config: NavigatorConfig


def alignment_samples(align_s, rate_hz):
    """Number of log samples in an alignment interval of align_s seconds."""
    return int(round(align_s * rate_hz))


def navigate(
    log,
    start,
    config=None,
    *,
    rate_hz=IMU_RATE_HZ,
    where="IMU log",
    altimeter_m=None,
    truth=None,
    truth_where="truth.csv",
    increments="integrating",
):
    """Align on the first ``config.align_s`` seconds of a log (or start from the truth) and
    navigate the rest.

    Parameters
    ----------
    log : files.imu_log.ImuLog
        n samples: times t_s (n,), absolute rates omega_dps (n, 3) in deg/s and specific
        forces f_mps2 (n, 3) in m/s^2, instrument axes.
    start : nav.start.StartPoint
        Geodetic latitude, longitude (deg) and ellipsoidal height (m) during the alignment.
    config : nav.config.NavigatorConfig or None
        Method, gravity model, vertical mode (its altimeter's loop time constant), start
        (``init``) and alignment time (default DEFAULT_ALIGN_S), checked when it was made.
    rate_hz : float
        The log's sample rate, Hz.
    where : str or Path
        What InputError names for a bad input (the log's file).
    altimeter_m : (n,) array or None
        For the baro modes, the altimeter's heights at every sample time, m.
    truth : DataFrame or None
        The truth (tables.NAV_COLUMNS), for init truth.
    truth_where : str or Path
        What InputError names for a missing truth row (the truth file).
    increments : str
        Method precise only: what the log's samples are, a name of nav.precise.INCREMENTS
        ("integrating", an IMU's increments; "exact", the flights' exact increments, run.json
        imu.increments).

    Returns
    -------
    Navigation
        The alignment and the state at every sample from the end of the alignment on.

    Raises
    ------
    InputError
        An impossible start, a log too short, an alignment interval in which the aircraft
        moves, a baro mode without an altimeter of the log's length, or init truth without a
        truth row at the first navigation sample.
    """
    config = NavigatorConfig() if config is None else config
    if not isinstance(config, NavigatorConfig):
        raise TypeError(f"config must be a nav.config.NavigatorConfig, not {config!r}")
    config = config.with_align_s(config.align_or_default_s)
    align_s = config.align_s
    if config.aided:
        if altimeter_m is None or len(altimeter_m) != len(log):
            raise InputError(
                where,
                f"vertical mode {config.vertical.label} needs altimeter heights at all "
                f"{len(log)} log samples",
            )
        if not np.isfinite(altimeter_m).all():
            raise InputError(where, "altimeter heights must all be finite")
    check_start(start, where)
    checks.number(rate_hz, where, "IMU rate", "Hz", 1.0, 1e5)
    n_align = alignment_samples(align_s, rate_hz)
    if len(log) < n_align + 2:
        raise InputError(
            where,
            f"the log holds {len(log) / rate_hz:.2f} s, not more than the alignment interval of "
            f"{align_s:g} s",
        )
    omega_radps = np.radians(log.omega_dps)
    if config.init == Init.TRUTH:
        if truth is None:
            raise InputError(
                where, f"{named('init')} truth needs the run's truth.csv beside the log"
            )
        state = truth_start(truth, log.t_s[n_align], truth_where)
        check_start(
            StartPoint(np.degrees(state.lat_rad), np.degrees(state.lon_rad), state.alt_m),
            truth_where,
        )
        alignment = None
        L0, v0 = state.L, state.v_enu_mps
        lat_rad, lon_rad, alt_m = state.lat_rad, state.lon_rad, state.alt_m
    else:
        lat_rad, lon_rad, alt_m = np.radians(start.lat_deg), np.radians(start.lon_deg), start.alt_m
        problems = check_stationary(
            log.omega_dps[:n_align],
            log.f_mps2[:n_align],
            1.0 / rate_hz,
            gravity_manual_mps2(lat_rad, alt_m),
        )
        if problems:
            raise InputError(where, f"alignment interval (first {align_s:g} s): {problems[0]}")
        alignment = align(omega_radps[:n_align], log.f_mps2[:n_align], lat_rad)
        L0, v0 = alignment.L, np.zeros(3)
    dt_s = np.append(np.diff(log.t_s[n_align:]), 1.0 / rate_hz)
    aid = np.asarray(altimeter_m, dtype=float)[n_align:] if config.aided else None
    gains = loop_gains(config.vertical, config.altimeter.time_s)
    table = np.empty((len(log) - n_align, len(NAV_COLUMNS)))
    table[:, 0] = log.t_s[n_align:]
    args = (omega_radps[n_align:], log.f_mps2[n_align:], dt_s, L0, lat_rad, lon_rad, alt_m)
    gravity_model = int(config.gravity)
    if config.method == Method.PRECISE:
        k = n_align - 1  # the last sample of the alignment interval (at least a second long)
        before = (omega_radps[k], log.f_mps2[k], log.t_s[k + 1] - log.t_s[k])
        run_precise_kernel(
            *args,
            gravity_model,
            aid,
            gains,
            v0,
            before=before,
            lookahead=config.lookahead,
            increments=increments,
            out=table[:, 1:],
        )
    else:
        run_kernel(*args, gravity_model, aid, gains, v0, out=table[:, 1:])
    for angles in (slice(1, 3), slice(7, 10)):
        np.degrees(table[:, angles], out=table[:, angles])
    frame = pd.DataFrame(table, columns=list(NAV_COLUMNS), copy=False)
    return Navigation(alignment=alignment, frame=frame, config=config)
