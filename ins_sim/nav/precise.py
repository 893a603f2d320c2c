"""The strapdown navigator, method ``precise`` (docs/algorithms.md, "The navigator, method
precise"): the attitude by the rotation vector with the coning correction, the velocity with
the rotation and sculling corrections, the Earth and transport rates over the interval, the
position by the trapezoid rule, the whole gravity vector of the chosen model.

Log sample i is an integrating IMU's output over [t_i, t_{i+1}], h = t_{i+1} - t_i: the angle
increment a_i = omega_i h (rad) and the velocity increment w_i = f_i h (m/s), instrument axes.
With the usual cross product x (the charter's hat(w) v is v x w) and the increments of the
sample before, the step from t_i to t_{i+1} is

    phi  = a_i + (a_{i-1} x a_i) / 12                            coning (Bortz; Savage 1998)
    w_b  = w_i + (a_i x w_i) / 2 + (a_{i-1} x w_i + w_{i-1} x a_i) / 12   rotation, sculling
    m    = state at t_i + h/2, extrapolated from t_{i-1} and t_i (latitude, height, V)
    zeta = (Omega_x(m) + u_x(m)) h                               eqs. 3.6, 3.7; Groves (5.44)
    V   += (w_b' - zeta x w_b' / 2) + [g_x(m) + hat(Omega_x + 2 u_x)(m) V(m)] h,
           w_b' = L^T w_b                                        Groves (5.84)-(5.86), (5.54)
    h, phi, lambda by the trapezoid rule on V(t_i), V(t_{i+1})   Groves (5.56)
    A_z  = exp(hat(phi)) A_z,  A_x = exp(hat(zeta)) A_x          eq. 3.12; Groves (5.73), (5.77)

With ``lookahead`` the slopes a_i - a_{i-1}, w_i - w_{i-1} of the two corrections become the
central (a_{i+1} - a_{i-1})/2, (w_{i+1} - w_{i-1})/2: exact for rates quadratic in time
instead of linear, and usable only after the flight. The baro loops of nav.vertical enter as
in the manual's method, their terms taken at t_i.
"""

import numpy as np
from numba import njit

from ins_sim.constants import EARTH_RATE_RADPS
from ins_sim.nav.attitude import angles_of, copy_into, matmul_into, rotation_exp_into
from ins_sim.nav.earth import gravity_enu_mps2, radii_m

INCREMENTS = ("integrating", "exact")
"""What a log's samples are: an integrating IMU's increments, or the exact increments of the
project's flights (run.json imu.increments; docs/formats.md)."""
CONING = 1.0 / 12.0
"""Weight of a x (slope of a) in the coning term and of the sculling term: the rotation
vector's second-order term (1/2) integral of alpha x omega over the interval, for a rate
linear in time (Bortz's equation; Savage 1998, Part 1)."""


@njit(cache=True, inline="always")
def _cross(a1, a2, a3, b1, b2, b3):
    return a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1


STEP_STATE = 19
"""Length of the step's scalar state (``precise_step``): 0-2 latitude, longitude (rad),
height (m); 3-5 velocity East, North, Up (m/s); 6-11 the latitude, height, velocity and
interval of the step before (for the middle of the interval); 12-14 and 15-17 the angle and
velocity increments of the sample before (coning and sculling slopes); 18 the baro loop's
vertical-acceleration estimate. With the attitude pair A_z, A_x it is all the navigator
carries from one step to the next."""


def start_state(lat0_rad, lon0_rad, alt0_m, v0_enu_mps, before):
    """The step state (STEP_STATE,) at the first sample: the position and velocity, the
    middle-of-interval history equal to them (interval 1 s, unused at the first step), and the
    increments of the sample ``before`` (7,): omega (rad/s), f (m/s^2), its interval (s)."""
    state = np.zeros(STEP_STATE)
    state[0:3] = lat0_rad, lon0_rad, alt0_m
    state[3:6] = v0_enu_mps
    state[6:8] = lat0_rad, alt0_m
    state[8:11] = v0_enu_mps
    state[11] = 1.0
    state[12:15] = np.asarray(before[0:3]) * before[6]
    state[15:18] = np.asarray(before[3:6]) * before[6]
    return state


@njit(cache=True, inline="always")
def attitude_into(a_z, a_x, L):
    """L = A_z A_x^T (eq. 3.5's product), written into L."""
    for r in range(3):
        for k in range(3):
            L[r, k] = a_z[r, 0] * a_x[k, 0] + a_z[r, 1] * a_x[k, 1] + a_z[r, 2] * a_x[k, 2]


@njit(cache=True)
def precise_step(
    state,
    a_z,
    a_x,
    L,
    rot,
    tmp,
    a1,
    a2,
    a3,
    w1,
    w2,
    w3,
    n1,
    n2,
    n3,
    m1,
    m2,
    m3,
    lookahead,
    h,
    weight,
    gravity_model,
    aided,
    altimeter_m,
    k1,
    k2,
    k3,
):
    """One step of the precise method from t_i to t_{i+1} = t_i + h, in place.

    state (STEP_STATE,), a_z, a_x (3, 3): the navigator's state at t_i, L = A_z A_x^T at t_i
    (attitude_into); rot, tmp: (3, 3) scratch. a (rad), w (m/s): the angle and velocity
    increments of sample i; n, m those of sample i + 1, used for the central slopes when
    ``lookahead``. weight: of the coning and sculling terms (CONING, or 0 for exact
    increments). With ``aided`` the baro loop's gains k1, k2, k3 mix in the altimeter height
    ``altimeter_m`` at t_i (nav.vertical).
    """
    lat, lon, alt = state[0], state[1], state[2]
    v1, v2, v3 = state[3], state[4], state[5]
    lat_p, alt_p, v1_p, v2_p, v3_p, h_p = (
        state[6],
        state[7],
        state[8],
        state[9],
        state[10],
        state[11],
    )
    pa1, pa2, pa3 = state[12], state[13], state[14]
    pw1, pw2, pw3 = state[15], state[16], state[17]
    bias_estimate = state[18]
    u = EARTH_RATE_RADPS
    if lookahead:
        sa1 = 0.5 * (n1 - pa1)
        sa2 = 0.5 * (n2 - pa2)
        sa3 = 0.5 * (n3 - pa3)
        sw1 = 0.5 * (m1 - pw1)
        sw2 = 0.5 * (m2 - pw2)
        sw3 = 0.5 * (m3 - pw3)
    else:
        sa1, sa2, sa3 = a1 - pa1, a2 - pa2, a3 - pa3
        sw1, sw2, sw3 = w1 - pw1, w2 - pw2, w3 - pw3
    # coning: phi = a + a x (slope of a) / 12, equal to (a_prev x a)/12 for the backward slope
    c1, c2, c3 = _cross(a1, a2, a3, sa1, sa2, sa3)
    phi1, phi2, phi3 = a1 + weight * c1, a2 + weight * c2, a3 + weight * c3
    # velocity increment in the instrument axes of t_i: rotation and sculling corrections
    r1, r2, r3 = _cross(a1, a2, a3, w1, w2, w3)
    s1, s2, s3 = _cross(a1, a2, a3, sw1, sw2, sw3)
    q1, q2, q3 = _cross(w1, w2, w3, sa1, sa2, sa3)
    b1 = w1 + 0.5 * r1 + weight * (s1 + q1)
    b2 = w2 + 0.5 * r2 + weight * (s2 + q2)
    b3 = w3 + 0.5 * r3 + weight * (s3 + q3)
    # the middle of the interval, extrapolated from the last two sample times
    x = 0.5 * h / h_p
    lat_m = lat + x * (lat - lat_p)
    alt_m = alt + x * (alt - alt_p)
    vm1, vm2, vm3 = v1 + x * (v1 - v1_p), v2 + x * (v2 - v2_p), v3 + x * (v3 - v3_p)
    r_east, r_north = radii_m(lat_m)
    cos_lat = np.cos(lat_m)
    sin_lat = np.sin(lat_m)
    transport_e = -vm2 / (r_north + alt_m)
    transport_n = vm1 / (r_east + alt_m)
    transport_u = vm1 * sin_lat / cos_lat / (r_east + alt_m)
    u2 = u * cos_lat
    u3 = u * sin_lat
    z1, z2, z3 = transport_e * h, (transport_n + u2) * h, (transport_u + u3) * h
    g1, g2, g3 = gravity_enu_mps2(gravity_model, lat_m, alt_m)
    # L^T w_b, then the turn of the geographic axes over the interval (I - zeta x / 2)
    fx1 = L[0, 0] * b1 + L[1, 0] * b2 + L[2, 0] * b3
    fx2 = L[0, 1] * b1 + L[1, 1] * b2 + L[2, 1] * b3
    fx3 = L[0, 2] * b1 + L[1, 2] * b2 + L[2, 2] * b3
    e1, e2, e3 = _cross(z1, z2, z3, fx1, fx2, fx3)
    c_e = transport_e
    c_n = transport_n + 2.0 * u2
    c_u = transport_u + 2.0 * u3
    # hat(w) V = V x w (eq. 3.4's sign), at the middle of the interval
    dv1 = fx1 - 0.5 * e1 + (vm2 * c_u - vm3 * c_n + g1) * h
    dv2 = fx2 - 0.5 * e2 + (vm3 * c_e - vm1 * c_u + g2) * h
    dv3 = fx3 - 0.5 * e3 + (vm1 * c_n - vm2 * c_e + g3) * h
    damping = 0.0
    if aided:
        e = alt - altimeter_m
        damping = k1 * e
        dv3 = dv3 - (k2 * e + bias_estimate) * h
        bias_estimate += k3 * e * h
    lat_p, alt_p, v1_p, v2_p, v3_p, h_p = lat, alt, v1, v2, v3, h
    v1 += dv1
    v2 += dv2
    v3 += dv3
    alt += (0.5 * (v3_p + v3) - damping) * h
    alt_mid = 0.5 * (alt_p + alt)
    lat += 0.5 * (v2_p + v2) * h / (r_north + alt_mid)
    lon += 0.5 * (v1_p + v1) * h / ((r_east + alt_mid) * cos_lat)
    rotation_exp_into(phi1, phi2, phi3, 1.0, rot)
    matmul_into(rot, a_z, tmp)
    copy_into(tmp, a_z)
    rotation_exp_into(z1, z2, z3, 1.0, rot)
    matmul_into(rot, a_x, tmp)
    copy_into(tmp, a_x)
    state[0], state[1], state[2] = lat, lon, alt
    state[3], state[4], state[5] = v1, v2, v3
    state[6], state[7], state[8], state[9], state[10], state[11] = (
        lat_p,
        alt_p,
        v1_p,
        v2_p,
        v3_p,
        h_p,
    )
    state[12], state[13], state[14] = a1, a2, a3
    state[15], state[16], state[17] = w1, w2, w3
    state[18] = bias_estimate


@njit(cache=True)
def _precise_kernel(
    omega_radps,
    f_mps2,
    dt_s,
    L0,
    state,
    gravity_model,
    altimeter_m,
    k1,
    k2,
    k3,
    lookahead,
    weight,
    out,
):
    """Fill out[i] with the state at sample time i; sample i moves it from t_i to t_{i+1}.

    state: the step state at the first sample (start_state), advanced in place. weight: of
    the coning and sculling terms, CONING for an integrating IMU's log, 0 for a log of exact
    increments (flight.imu_synth), which holds them already. An empty altimeter_m is the free
    vertical channel; else altimeter_m[i] is the altimeter height at t_i.
    """
    a_z = np.empty((3, 3))
    copy_into(L0, a_z)
    a_x = np.zeros((3, 3))
    for r in range(3):
        a_x[r, r] = 1.0
    rot = np.empty((3, 3))
    tmp = np.empty((3, 3))
    L = np.empty((3, 3))
    aided = altimeter_m.shape[0] > 0
    n = out.shape[0]
    for i in range(n):
        attitude_into(a_z, a_x, L)
        psi, theta, gamma = angles_of(L)
        for k in range(6):
            out[i, k] = state[k]
        out[i, 6] = psi
        out[i, 7] = theta
        out[i, 8] = gamma
        if i == n - 1:
            break
        h = dt_s[i]
        n1, n2, n3, m1, m2, m3 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if lookahead:
            h_n = dt_s[i + 1]
            n1, n2, n3 = (
                omega_radps[i + 1, 0] * h_n,
                omega_radps[i + 1, 1] * h_n,
                omega_radps[i + 1, 2] * h_n,
            )
            m1, m2, m3 = f_mps2[i + 1, 0] * h_n, f_mps2[i + 1, 1] * h_n, f_mps2[i + 1, 2] * h_n
        precise_step(
            state,
            a_z,
            a_x,
            L,
            rot,
            tmp,
            omega_radps[i, 0] * h,
            omega_radps[i, 1] * h,
            omega_radps[i, 2] * h,
            f_mps2[i, 0] * h,
            f_mps2[i, 1] * h,
            f_mps2[i, 2] * h,
            n1,
            n2,
            n3,
            m1,
            m2,
            m3,
            lookahead,
            h,
            weight,
            gravity_model,
            aided,
            altimeter_m[i] if aided else 0.0,
            k1,
            k2,
            k3,
        )


def run_precise_kernel(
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
    before=None,
    lookahead=False,
    out=None,
    increments="integrating",
):
    """Navigate n samples by the precise method from the state (L0, position, v0) at the first.

    Parameters
    ----------
    omega_radps, f_mps2 : (n, 3) arrays
        Mean rate (rad/s) and mean specific force (m/s^2) of each interval, instrument axes.
    dt_s : (n,) array
        dt_s[i] = t_{i+1} - t_i, s (the last one unused).
    L0 : (3, 3) array
        Attitude at the first sample, geographic to instrument axes.
    lat0_rad, lon0_rad, alt0_m : float
        Position at the first sample: geodetic latitude and longitude (rad), height (m).
    gravity_model : int
        A member of nav.config.Gravity (its integer).
    altimeter_m : (n,) array or None
        None for the free vertical channel; else the altimeter height at each sample time, m,
        mixed in with the gains (k1, k2, k3) of nav.vertical.loop_gains.
    v0_enu_mps : (3,) sequence
        Velocity at the first sample, East, North, Up, m/s.
    before : (omega (3,), f (3,), dt) or None
        The sample before the first, for the first step's corrections (None: the first
        sample stands in for it, and the first step has no coning or sculling term).
    lookahead : bool
        Central slopes from the samples on both sides (post-processing) instead of the sample
        before only.
    out : (n, 9) array or None
        Where to write the states (an array or a view); a new array if None.
    increments : str
        What the log's samples are (INCREMENTS): "integrating", an integrating IMU's angle
        and velocity increments over each interval (the coning and sculling terms apply), or
        "exact", the rotation vector of each interval's attitude change and the velocity
        increment resolved at its middle, as flight.imu_synth writes them (they hold both
        terms already, and the rotation term alone remains).

    Returns
    -------
    (n, 9) array
        The state at each sample time, as navigator.N_STATE.
    """
    omega = np.ascontiguousarray(omega_radps, dtype=np.float64)
    f = np.ascontiguousarray(f_mps2, dtype=np.float64)
    dt = np.ascontiguousarray(dt_s, dtype=np.float64)
    if before is None:
        before = (omega[0], f[0], dt[0])
    packed = np.concatenate([np.asarray(before[0], float), np.asarray(before[1], float)])
    packed = np.append(packed, float(before[2]))
    out = np.empty((len(omega), 9)) if out is None else out
    altimeter = (
        np.empty(0) if altimeter_m is None else np.ascontiguousarray(altimeter_m, dtype=np.float64)
    )
    k1, k2, k3 = (float(k) for k in gains)
    state = start_state(lat0_rad, lon0_rad, alt0_m, v0_enu_mps, packed)
    _precise_kernel(
        omega,
        f,
        dt,
        np.ascontiguousarray(L0, dtype=np.float64),
        state,
        int(gravity_model),
        altimeter,
        k1,
        k2,
        k3,
        bool(lookahead),
        CONING if increments == "integrating" else 0.0,
        out,
    )
    return out
