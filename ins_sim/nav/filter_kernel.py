"""The compiled loop of the aided navigator (nav.aided; docs/filter.md): the precise strapdown
step of nav.precise with the bias estimates taken out of the increments, the error-state
covariance propagated on a sub-grid, GNSS, zero-velocity and zero-rate updates with a chi^2
gate, and the estimate fed back into the navigation state after each update.

Error state (indices of docs/filter.md, "State"), each error estimate minus truth:
0-2 position East, North, Up (m); 3-5 velocity East, North, Up (m/s); 6-8 the attitude error
phi (rad, geographic axes), C_hat = (E - [phi x]) C with C = L^T; 9-11 gyro bias (random
constant plus rate random walk, rad/s); 12-14 accelerometer bias (m/s^2); then, when the
sensor model has them, the gyro and the accelerometer first-order Gauss-Markov biases (three
each), the scale-factor errors (gyro z1-z3, then accelerometer; dimensionless) and the
misalignments (gyro, then accelerometer, the off-diagonal elements M[i, j] in MISALIGNED's
order; rad), the increments corrected as y = y~ - b - (diag(s) + M) y~ (_corrected). [a x] is
the usual cross-product matrix here, not the manual's hat (docs/conventions.md).
"""

import numpy as np
from numba import njit

from ins_sim.constants import EARTH_RATE_RADPS
from ins_sim.nav.attitude import angles_of, copy_into, rotation_exp_into
from ins_sim.nav.earth import gravity_enu_mps2, radii_m
from ins_sim.nav.precise import attitude_into, precise_step

KIND_GNSS = 0
KIND_ZUPT = 1
KIND_ZERO_RATE = 2
KIND_LEVEL = 3
KIND_ALTIMETER = 4
MIN_RATE_NOISE_RADPS = 1e-9
MIN_FORCE_NOISE_MPS2 = 1e-7
"""Floors of the fine alignment's measurement noise, for a log without white noise."""
STILL_SPEED_MPS = 0.5
"""Zero-velocity updates after the alignment only while the filter's speed is below this."""
STILL_RATE_RADPS = 8.7e-4
"""... and the interval's mean rate differs from Earth rate by less than this (0.05 deg/s,
alignment.MAX_RATE_SPREAD_DPS) ..."""
STILL_FORCE_MPS2 = 0.05
"""... and the interval's mean horizontal specific force is below this (5 mg)."""
MISALIGNED = ((0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1))
"""The misalignment states' elements (i, j) of M, row by row, for each triad."""
MIS_ROW = np.array([i for i, _ in MISALIGNED], dtype=np.int64)
MIS_COL = np.array([j for _, j in MISALIGNED], dtype=np.int64)


@njit(cache=True, inline="always")
def _skew(a0, a1, a2, out, r, c):
    """Write [a x] (the usual cross-product matrix) into out[r:r+3, c:c+3]."""
    out[r, c] = 0.0
    out[r, c + 1] = -a2
    out[r, c + 2] = a1
    out[r + 1, c] = a2
    out[r + 1, c + 1] = 0.0
    out[r + 1, c + 2] = -a0
    out[r + 2, c] = -a1
    out[r + 2, c + 1] = a0
    out[r + 2, c + 2] = 0.0


@njit(cache=True, inline="always")
def _copy1(a, out):
    """out = a for 1-D arrays, element by element (numba compiles a slice assignment with its
    shape checks in seconds)."""
    for k in range(a.shape[0]):
        out[k] = a[k]


@njit(cache=True, inline="always")
def _copy2(a, out):
    """out = a for 2-D arrays, element by element (as _copy1)."""
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            out[i, j] = a[i, j]


@njit(cache=True)
def _corrected(omega, f, i, bias, i_gg, i_ga, i_sf, i_ma, out):
    """out = the rate (rad/s) and specific force (m/s^2) of sample i, instrument axes, less
    the estimates: y~ - b - (diag(s) + M) y~, b the constant plus Gauss-Markov bias, s the
    scale-factor and M the misalignment errors (first order in s and M)."""
    for k in range(3):
        bg = bias[k]
        ba = bias[3 + k]
        if i_gg >= 0:
            bg += bias[i_gg - 9 + k]
        if i_ga >= 0:
            ba += bias[i_ga - 9 + k]
        out[k] = omega[i, k] - bg
        out[3 + k] = f[i, k] - ba
    if i_sf >= 0:
        for k in range(3):
            out[k] -= bias[i_sf - 9 + k] * omega[i, k]
            out[3 + k] -= bias[i_sf - 6 + k] * f[i, k]
    if i_ma >= 0:
        for p in range(6):
            r, c = MIS_ROW[p], MIS_COL[p]
            out[r] -= bias[i_ma - 9 + p] * omega[i, c]
            out[3 + r] -= bias[i_ma - 3 + p] * f[i, c]


@njit(cache=True)
def _mm(a, b, out):
    """out = a b for 2-D arrays (out distinct from a and b). The zeros of a are skipped: the
    error model's F and Phi are zero or the identity outside the navigation rows. The sums
    run over k in increasing order, as the dense product's."""
    n, m = a.shape
    p = b.shape[1]
    for i in range(n):
        for j in range(p):
            out[i, j] = 0.0
        for k in range(m):
            x = a[i, k]
            if x != 0.0:
                for j in range(p):
                    out[i, j] += x * b[k, j]


@njit(cache=True)
def _mmt(a, b, out):
    """out = a b^T, over the nonzeros of each row of b (sums in increasing k, as _mm)."""
    n, m = a.shape
    p = b.shape[0]
    nonzero = np.empty(m, dtype=np.int64)
    for j in range(p):
        count = 0
        for k in range(m):
            if b[j, k] != 0.0:
                nonzero[count] = k
                count += 1
        for i in range(n):
            s = 0.0
            for q in range(count):
                k = nonzero[q]
                s += a[i, k] * b[j, k]
            out[i, j] = s


@njit(cache=True)
def _cholesky_inverse(S, out, white, y):
    """out = S^-1 of a symmetric positive definite S by Cholesky S = G G^T, and white =
    G^-1 y (the whitened innovation, unit covariance); False if S is not positive."""
    m = S.shape[0]
    G = np.zeros((m, m))
    for j in range(m):
        d = S[j, j]
        for k in range(j):
            d -= G[j, k] * G[j, k]
        if not d > 0.0:
            return False
        G[j, j] = np.sqrt(d)
        for i in range(j + 1, m):
            s = S[i, j]
            for k in range(j):
                s -= G[i, k] * G[j, k]
            G[i, j] = s / G[j, j]
    # inverse of the lower factor, then S^-1 = G^-T G^-1
    Gi = np.zeros((m, m))
    for i in range(m):
        Gi[i, i] = 1.0 / G[i, i]
        for j in range(i):
            s = 0.0
            for k in range(j, i):
                s -= G[i, k] * Gi[k, j]
            Gi[i, j] = s / G[i, i]
    for i in range(m):
        for j in range(m):
            s = 0.0
            for k in range(max(i, j), m):
                s += Gi[k, i] * Gi[k, j]
            out[i, j] = s
        s = 0.0
        for k in range(i + 1):
            s += Gi[i, k] * y[k]
        white[i] = s
    return True


@njit(cache=True)
def _update(P, H, R, y, gate, x_out, work, white):
    """Kalman update of the error state with innovation y, Joseph form.

    Returns (nis, gated): the normalised innovation squared y^T S^-1 y, S = H P H^T + R,
    and True when it is above ``gate`` (then P is left alone and x_out is zero); white[:m]
    the whitened y."""
    nx = P.shape[0]
    m = H.shape[0]
    PHt = np.empty((nx, m))
    _mmt(P, H, PHt)
    S = np.empty((m, m))
    _mm(H, PHt, S)
    for i in range(m):
        for j in range(m):
            S[i, j] += R[i, j]
    Si = np.empty((m, m))
    x_out[:] = 0.0
    white[:] = np.nan
    if not _cholesky_inverse(S, Si, white, y):
        return np.inf, True
    nis = 0.0
    for i in range(m):
        for j in range(m):
            nis += y[i] * Si[i, j] * y[j]
    if nis > gate:
        return nis, True
    K = np.empty((nx, m))
    _mm(PHt, Si, K)
    for i in range(nx):
        s = 0.0
        for j in range(m):
            s += K[i, j] * y[j]
        x_out[i] = s
    # Joseph form: (E - K H) P (E - K H)^T + K R K^T
    A = np.empty((nx, nx))
    _mm(K, H, A)
    for i in range(nx):
        for j in range(nx):
            A[i, j] = -A[i, j]
        A[i, i] += 1.0
    _mm(A, P, work)
    _mmt(work, A, P)
    KR = np.empty((nx, m))
    _mm(K, R, KR)
    KRK = np.empty((nx, nx))
    _mmt(KR, K, KRK)
    for i in range(nx):
        for j in range(i, nx):
            value = 0.5 * (P[i, j] + P[j, i] + KRK[i, j] + KRK[j, i])
            P[i, j] = value
            P[j, i] = value
    return nis, False


@njit(cache=True)
def _feedback(x, state, a_z, a_x, L, bias, rot, tmp):
    """Correct the navigation state by the error estimate x (estimate minus truth) and set
    x's navigation part's effect: position and velocity less their errors (the step state's
    history moved with them), L = L_hat exp(-[phi x]) (A_z = L, A_x = E), biases less theirs."""
    lat, alt = state[0], state[2]
    r_east, r_north = radii_m(lat)
    d_lat = x[1] / (r_north + alt)
    d_lon = x[0] / ((r_east + alt) * np.cos(lat))
    state[0] -= d_lat
    state[1] -= d_lon
    state[2] -= x[2]
    state[6] -= d_lat
    state[7] -= x[2]
    for k in range(3):
        state[3 + k] -= x[3 + k]
        state[8 + k] -= x[3 + k]
    # the manual's exp(hat(phi)) is exp(-[phi x]) (docs/conventions.md)
    rotation_exp_into(x[6], x[7], x[8], 1.0, rot)
    attitude_into(a_z, a_x, L)
    for i in range(3):
        for j in range(3):
            s = 0.0
            for k in range(3):
                s += L[i, k] * rot[k, j]
            tmp[i, j] = s
    copy_into(tmp, a_z)
    for i in range(3):
        for j in range(3):
            a_x[i, j] = 1.0 if i == j else 0.0
    attitude_into(a_z, a_x, L)
    for k in range(bias.shape[0]):
        bias[k] -= x[9 + k]


@njit(cache=True)
def _reset_covariance(P, x, work):
    """P = J P J^T with J the identity but for J_phi = E + [phi_hat x]/2: after the attitude
    estimate phi_hat is fed back, the new attitude error is e + phi_hat x e / 2 to first order
    in the remaining error e (exp([(phi_hat + e) x]) exp(-[phi_hat x]), Baker-Campbell-
    Hausdorff; docs/filter.md, "Feedback")."""
    nx = P.shape[0]
    h0, h1, h2 = 0.5 * x[6], 0.5 * x[7], 0.5 * x[8]
    # rows: work = J P
    for j in range(nx):
        a0, a1, a2 = P[6, j], P[7, j], P[8, j]
        work[6, j] = a0 - h2 * a1 + h1 * a2
        work[7, j] = a1 + h2 * a0 - h0 * a2
        work[8, j] = a2 - h1 * a0 + h0 * a1
    for j in range(nx):
        P[6, j] = work[6, j]
        P[7, j] = work[7, j]
        P[8, j] = work[8, j]
    # columns: P = (J P) J^T
    for i in range(nx):
        a0, a1, a2 = P[i, 6], P[i, 7], P[i, 8]
        P[i, 6] = a0 - h2 * a1 + h1 * a2
        P[i, 7] = a1 + h2 * a0 - h0 * a2
        P[i, 8] = a2 - h1 * a0 + h0 * a1


@njit(cache=True)
def _second_order(P, w, q2):
    """q2 = the covariance of the velocity error's second-order growth over a step whose
    specific-force increment is w (m/s, geographic axes). The computed force is
    exp(-[phi x]) f; its second-order term (1/2)[phi x]^2 w = (1/2) phi^T A_r phi in each axis
    r, A_r = (e_r w^T + w e_r^T)/2 - w_r E, is left out of the linear model. For a Gaussian
    phi ~ N(0, M) its covariance is (1/2) tr(A_r M A_s M) (the truncated second-order filter,
    Gelb 1974, section 6.1); with a heading error c it is (1/2) P_cc^2 of the horizontal
    increment's square, the along-track error -(c^2/2) w of a run-up from rest
    (docs/filter.md, "Second-order term")."""
    AM = np.empty((3, 3, 3))
    for r in range(3):
        for a in range(3):
            for b in range(3):
                acc = 0.0
                for c in range(3):
                    # A_r[a, c]
                    value = -w[r] if a == c else 0.0
                    if a == r:
                        value += 0.5 * w[c]
                    if c == r:
                        value += 0.5 * w[a]
                    acc += value * P[6 + c, 6 + b]
                AM[r, a, b] = acc
    for r in range(3):
        for s in range(3):
            acc = 0.0
            for a in range(3):
                for b in range(3):
                    acc += AM[r, a, b] * AM[s, b, a]
            q2[r, s] = 0.5 * acc


@njit(cache=True)
def _levelling_mix(P):
    """Add to the tilts' covariance the levelling updates' second-order error: the rotation
    vector's heading part c turns the up axis's displacement (b, -a) of the tilts (a, b) by
    c/2, (b, -a) + (c/2)(a, b), which the linear model leaves out; the tilts the alignment
    found are off by (c/2) R90 (a, b), R90 (x, y) = (-y, x), the same through the whole
    alignment (c and the tilts do not change at rest), and a linear filter cannot learn it.
    Its second moment for Gaussian errors (Isserlis' theorem) is added, the mean square error
    the covariance stands for: (1/4) R90 (P_cc P_hh + 2 P_hc P_ch) R90^T (docs/filter.md,
    "Fine alignment")."""
    pcc = P[8, 8]
    m00 = 0.25 * (pcc * P[6, 6] + 2.0 * P[6, 8] * P[6, 8])
    m01 = 0.25 * (pcc * P[6, 7] + 2.0 * P[6, 8] * P[7, 8])
    m11 = 0.25 * (pcc * P[7, 7] + 2.0 * P[7, 8] * P[7, 8])
    # R90 M R90^T = [[m11, -m01], [-m01, m00]]
    P[6, 6] += m11
    P[7, 7] += m00
    P[6, 7] -= m01
    P[7, 6] -= m01


@njit(cache=True)
def _measure(P, H, R, y, gate, xhat, dx, work, white):
    """An update with innovation y - H xhat (_update); its estimate is added to xhat."""
    nx = P.shape[0]
    for r in range(H.shape[0]):
        acc = 0.0
        for k in range(nx):
            acc += H[r, k] * xhat[k]
        y[r] -= acc
    nis, gated = _update(P, H, R, y, gate, dx, work, white)
    if not gated:
        for k in range(nx):
            xhat[k] += dx[k]
    return nis, gated


@njit(cache=True)
def _transition(F, Qc, h, Phi, Qd, work, work2):
    """Phi = E + F h + F^2 h^2/2 and Qd = Qc h + (F Qc + Qc F^T) h^2/2 + F Qc F^T h^3/3, the
    series of Van Loan's exact discretisation to second order in h (docs/filter.md)."""
    nx = F.shape[0]
    _mm(F, F, work)
    for i in range(nx):
        for j in range(nx):
            Phi[i, j] = F[i, j] * h + 0.5 * work[i, j] * h * h
        Phi[i, i] += 1.0
    _mm(F, Qc, work)  # F Qc
    _mmt(work, F, work2)  # F Qc F^T
    for i in range(nx):
        for j in range(nx):
            Qd[i, j] = (
                Qc[i, j] * h + 0.5 * (work[i, j] + work[j, i]) * h * h + work2[i, j] * h**3 / 3.0
            )


@njit(cache=True)
def _propagate(P, Phi, Qd, work):
    """P = Phi P Phi^T + Qd."""
    _mm(Phi, P, work)
    _mmt(work, Phi, P)
    nx = P.shape[0]
    for i in range(nx):
        for j in range(i, nx):
            value = 0.5 * (P[i, j] + P[j, i] + Qd[i, j] + Qd[j, i])
            P[i, j] = value
            P[j, i] = value


@njit(cache=True)
def _system(
    F,
    Qc,
    lat,
    alt,
    v1,
    v2,
    v3,
    C,
    fn,
    g_up,
    noise,
    gm_g,
    gm_a,
    tau_g,
    tau_a,
    wb,
    fb,
    i_gg,
    i_ga,
    i_sf,
    i_ma,
):
    """The continuous error model F and white-noise density Qc (docs/filter.md, "Error
    model") at the interval's mean C (instrument to geographic axes) and specific force fn
    (geographic axes), the state's position and velocity.

    noise (4, 3): ARW (rad/s/sqrt(Hz)), VRW (m/s^2/sqrt(Hz)), gyro and accelerometer rate
    random walks; gm_g, gm_a: steady sigma of the Gauss-Markov biases (rad/s, m/s^2), tau:
    their correlation times, i_gg, i_ga their first states; wb, fb: the interval's mean rate
    (rad/s) and specific force (m/s^2) in instrument axes, which the scale-factor (state i_sf)
    and misalignment (i_ma) errors multiply; the indices of nav.aided.StateLayout, negative
    for a block the model does not have."""
    F[:, :] = 0.0
    Qc[:, :] = 0.0
    r_east, r_north = radii_m(lat)
    rn, re = r_north + alt, r_east + alt
    tan_lat = np.sin(lat) / np.cos(lat)
    u = EARTH_RATE_RADPS
    w_ie = (0.0, u * np.cos(lat), u * np.sin(lat))
    w_en = (-v2 / rn, v1 / re, v1 * tan_lat / re)
    for k in range(3):
        F[k, 3 + k] = 1.0
    # dv' = fn x phi - C db_a - (2 w_ie + w_en) x dv + v x dw_en + 2g/R dh (up)
    _skew(fn[0], fn[1], fn[2], F, 3, 6)
    M = np.zeros((3, 3))
    M[0, 1] = -1.0 / rn
    M[1, 0] = 1.0 / re
    M[2, 0] = tan_lat / re
    W = np.zeros((3, 3))
    _skew(2.0 * w_ie[0] + w_en[0], 2.0 * w_ie[1] + w_en[1], 2.0 * w_ie[2] + w_en[2], W, 0, 0)
    V = np.zeros((3, 3))
    _skew(v1, v2, v3, V, 0, 0)
    for i in range(3):
        for j in range(3):
            s = -W[i, j]
            for k in range(3):
                s += V[i, k] * M[k, j]
            F[3 + i, 3 + j] = s
    F[5, 2] = 2.0 * g_up / np.sqrt(rn * re)
    # phi' = -w_in x phi + dw_en + C db_g
    _skew(-(w_ie[0] + w_en[0]), -(w_ie[1] + w_en[1]), -(w_ie[2] + w_en[2]), F, 6, 6)
    for i in range(3):
        for j in range(3):
            F[6 + i, 3 + j] = M[i, j]
            F[3 + i, 12 + j] = -C[i, j]
            F[6 + i, 9 + j] = C[i, j]
    for i in range(3):
        for j in range(3):
            qa = 0.0
            qv = 0.0
            for k in range(3):
                qa += C[i, k] * noise[0, k] ** 2 * C[j, k]
                qv += C[i, k] * noise[1, k] ** 2 * C[j, k]
            Qc[6 + i, 6 + j] = qa
            Qc[3 + i, 3 + j] = qv
    for k in range(3):
        Qc[9 + k, 9 + k] = noise[2, k] ** 2
        Qc[12 + k, 12 + k] = noise[3, k] ** 2
    if i_gg >= 0:
        for i in range(3):
            for j in range(3):
                F[6 + i, i_gg + j] = C[i, j]
            F[i_gg + i, i_gg + i] = -1.0 / tau_g[i]
            Qc[i_gg + i, i_gg + i] = 2.0 * gm_g[i] ** 2 / tau_g[i]
    if i_ga >= 0:
        for i in range(3):
            for j in range(3):
                F[3 + i, i_ga + j] = -C[i, j]
            F[i_ga + i, i_ga + i] = -1.0 / tau_a[i]
            Qc[i_ga + i, i_ga + i] = 2.0 * gm_a[i] ** 2 / tau_a[i]
    # the error of the corrected increment is -(db + diag(ds) y + dM y): phi' += C diag(w) ds_g
    # + C dM_g w, dv' -= C diag(f) ds_a + C dM_a f
    if i_sf >= 0:
        for i in range(3):
            for j in range(3):
                F[6 + i, i_sf + j] = C[i, j] * wb[j]
                F[3 + i, i_sf + 3 + j] = -C[i, j] * fb[j]
    if i_ma >= 0:
        for i in range(3):
            for p in range(6):
                F[6 + i, i_ma + p] = C[i, MIS_ROW[p]] * wb[MIS_COL[p]]
                F[3 + i, i_ma + 6 + p] = -C[i, MIS_ROW[p]] * fb[MIS_COL[p]]


@njit(cache=True)
def filter_kernel(
    omega_radps,
    f_mps2,
    dt_s,
    t_s,
    L0,
    state,
    gravity_model,
    lookahead,
    weight,
    P,
    noise,
    gm_g,
    gm_a,
    tau_g,
    tau_a,
    i_gg,
    i_ga,
    i_sf,
    i_ma,
    grid_n,
    n_align,
    fix_t,
    fix_pos,
    fix_vel,
    fix_sigma,
    lever_arm,
    zupt_sigma_mps,
    gates,
    out,
    grid_index,
    grid_P,
    grid_Ppred,
    grid_Phi,
    grid_x,
    grid_xp,
    grid_xr,
    grid_bias,
    grid_L,
    upd_t,
    upd_kind,
    upd_nis,
    upd_dof,
    upd_gated,
    upd_white,
    altimeter_m,
    alt_sigma_m,
    i_alt,
    store_smoother,
):
    """Run the aided navigator over the n samples (docs/filter.md); returns (grid points,
    updates) written.

    state (STEP_STATE,), L0: the start (nav.precise.start_state); P (nx, nx): the start's
    covariance, advanced in place. i_gg, i_ga, i_sf, i_ma: the first Gauss-Markov (three
    each), scale-factor (six) and misalignment (twelve) states (nav.aided.StateLayout),
    negative when the model has none. Fixes j: validity time fix_t[j] (s),
    antenna latitude, longitude (rad), height (m) fix_pos[j], velocity fix_vel[j] (NaN: none),
    one-sigma (horizontal, vertical, velocity) fix_sigma[j]. gates[dof]: the chi^2 gate of an
    update with dof measurements. Zero-velocity and zero-rate updates at every grid point inside
    the first n_align samples, zero-velocity ones later where the filter finds the aircraft
    still (STILL_*). Grid points every grid_n samples and at every update; at each, the index of
    its sample, the covariance after the update (and, for the smoother, before it and the
    transition from the point before), the correction applied, the bias estimates (instrument
    axes, rad/s then m/s^2; then the scale factors, the misalignments and the altimeter's bias,
    m) and L. With i_alt >= 0 the altimeter heights altimeter_m (n,) (sigma alt_sigma_m) update
    the height at every grid point after the alignment, their constant bias the state i_alt.
    """
    n = omega_radps.shape[0]
    nx = P.shape[0]
    nb = nx - 9
    a_z = np.empty((3, 3))
    copy_into(L0, a_z)
    a_x = np.zeros((3, 3))
    for k in range(3):
        a_x[k, k] = 1.0
    rot = np.empty((3, 3))
    tmp = np.empty((3, 3))
    L = np.empty((3, 3))
    bias = np.zeros(nb)  # constant gyro, accel, then Gauss-Markov parts
    F = np.empty((nx, nx))
    Qc = np.empty((nx, nx))
    Phi = np.empty((nx, nx))
    Qd = np.empty((nx, nx))
    work = np.empty((nx, nx))
    work2 = np.empty((nx, nx))
    x = np.zeros(nx)
    xhat = np.zeros(nx)  # the error estimate not yet fed back (the alignment's)
    xsum = np.zeros(nx)
    fsum = np.zeros(3)
    C = np.zeros((3, 3))
    fn = np.zeros(3)
    wsum = np.zeros(3)
    # False, as a runtime bool: precise_step's altimeter loop is the filter's measurement here,
    # and a literal False would compile precise_step a second time
    no_baro_loop = n < 0
    wb = np.zeros(3)
    fb = np.zeros(3)
    wc = np.empty(6)  # the corrected rate and specific force of a sample
    wn = np.empty(6)  # ... and of the next one (the lookahead)
    u = EARTH_RATE_RADPS
    span = 0.0
    count = 0
    n_grid = 0
    n_upd = 0
    j_fix = 0
    n_fix = fix_t.shape[0]
    H = np.zeros((6, nx))
    R = np.zeros((6, 6))
    y = np.zeros(6)
    prev = np.zeros(6)
    force_step = np.zeros(3)
    q2 = np.zeros((3, 3))
    attitude_into(a_z, a_x, L)
    for i in range(n):
        # a grid point at sample i: propagate P over the samples since the last one
        fix_here = j_fix < n_fix and fix_t[j_fix] <= t_s[i] + 1e-9
        point = i == 0 or count >= grid_n or fix_here or i == n - 1 or i == n_align
        if point and i > 0:
            for r in range(3):
                fn[r] = fn[r] / span
                wb[r] = wsum[r] / span
                fb[r] = fsum[r] / span
                for k in range(3):
                    C[r, k] = C[r, k] / count
            _system(
                F,
                Qc,
                state[0],
                state[2],
                state[3],
                state[4],
                state[5],
                C,
                fn,
                -gravity_enu_mps2(gravity_model, state[0], state[2])[2],
                noise,
                gm_g,
                gm_a,
                tau_g,
                tau_a,
                wb,
                fb,
                i_gg,
                i_ga,
                i_sf,
                i_ma,
            )
            if i <= n_align:
                # at rest the navigation errors stay: only the biases' own dynamics
                F[0:9, :] = 0.0
                Qc[0:9, :] = 0.0
                Qc[:, 0:9] = 0.0
            _transition(F, Qc, span, Phi, Qd, work, work2)
            if i > n_align:
                for r in range(3):
                    force_step[r] = fn[r] * span
                _second_order(P, force_step, q2)
            _propagate(P, Phi, Qd, work)
            for r in range(nx):
                acc = 0.0
                for k in range(nx):
                    acc += Phi[r, k] * xhat[k]
                x[r] = acc
            _copy1(x, xhat)
            if i > n_align:
                # the second-order term's covariance, its position part integrated over the step
                for r in range(3):
                    for k in range(3):
                        q = q2[r, k]
                        P[r, k] += 0.25 * span * span * q
                        P[r, 3 + k] += 0.5 * span * q
                        P[3 + r, k] += 0.5 * span * q
                        P[3 + r, 3 + k] += q
            # the Gauss-Markov estimates decay as their mean does
            if i_gg >= 0:
                for k in range(3):
                    bias[i_gg - 9 + k] *= np.exp(-span / tau_g[k])
            if i_ga >= 0:
                for k in range(3):
                    bias[i_ga - 9 + k] *= np.exp(-span / tau_a[k])
        if point:
            feedback_on = i >= n_align
            _copy1(xhat, grid_xp[n_grid])
            if store_smoother:
                _copy2(P, grid_Ppred[n_grid])
                if i > 0:
                    _copy2(Phi, grid_Phi[n_grid])
                else:
                    for r in range(nx):
                        for k in range(nx):
                            grid_Phi[n_grid, r, k] = 1.0 if r == k else 0.0
            xsum[:] = 0.0
            if i <= n_align and i > 0 and count > 0:
                # zero rate: the interval's mean rate less the bias is L u_x
                # (z = -db + L [u x] phi + noise; docs/filter.md)
                cl = np.cos(state[0])
                sl = np.sin(state[0])
                Hm = H[:3]
                Hm[:, :] = 0.0
                Rm = R[:3, :3]
                Rm[:, :] = 0.0
                uu = np.zeros((3, 3))
                _skew(0.0, u * cl, u * sl, uu, 0, 0)
                for r in range(3):
                    y[r] = wsum[r] / span - (L[r, 1] * u * cl + L[r, 2] * u * sl)
                    for k in range(3):
                        s = 0.0
                        for q in range(3):
                            s += L[r, q] * uu[q, k]
                        Hm[r, 6 + k] = s
                    Hm[r, 9 + r] = -1.0
                    if i_gg >= 0:
                        Hm[r, i_gg + r] = -1.0
                    if i_sf >= 0:
                        Hm[r, i_sf + r] = -wb[r]
                    Rm[r, r] = max(noise[0, r] ** 2 / span, MIN_RATE_NOISE_RADPS**2)
                if i_ma >= 0:
                    for p in range(6):
                        Hm[MIS_ROW[p], i_ma + p] = -wb[MIS_COL[p]]
                nis, gated = _measure(
                    P,
                    Hm,
                    Rm,
                    y[:3],
                    gates[3],
                    xhat,
                    x,
                    work,
                    upd_white[n_upd],
                )
                upd_t[n_upd] = t_s[i]
                upd_kind[n_upd] = KIND_ZERO_RATE
                upd_nis[n_upd] = nis
                upd_dof[n_upd] = 3
                upd_gated[n_upd] = gated
                n_upd += 1
                # at rest the mean specific force less the bias is L (0, 0, g):
                # z = -db_a + L [g x] phi + noise (v' = 0, the zero-velocity condition)
                Hm[:, :] = 0.0
                Rm[:, :] = 0.0
                gup = -gravity_enu_mps2(gravity_model, state[0], state[2])[2]
                for r in range(3):
                    y[r] = fsum[r] / span - L[r, 2] * gup
                    # L [g x] with g = (0, 0, gup): [g x] e_E = (0, gup, 0) and [g x] e_N =
                    # (-gup, 0, 0), so the columns are (gup L[:, 1], -gup L[:, 0], 0)
                    Hm[r, 6] = gup * L[r, 1]
                    Hm[r, 7] = -gup * L[r, 0]
                    Hm[r, 12 + r] = -1.0
                    if i_ga >= 0:
                        Hm[r, i_ga + r] = -1.0
                    if i_sf >= 0:
                        Hm[r, i_sf + 3 + r] = -fb[r]
                    Rm[r, r] = max(noise[1, r] ** 2 / span, MIN_FORCE_NOISE_MPS2**2)
                if i_ma >= 0:
                    for p in range(6):
                        Hm[MIS_ROW[p], i_ma + 6 + p] = -fb[MIS_COL[p]]
                nis, gated = _measure(
                    P,
                    Hm,
                    Rm,
                    y[:3],
                    gates[3],
                    xhat,
                    x,
                    work,
                    upd_white[n_upd],
                )
                upd_t[n_upd] = t_s[i]
                upd_kind[n_upd] = KIND_LEVEL
                upd_nis[n_upd] = nis
                upd_dof[n_upd] = 3
                upd_gated[n_upd] = gated
                n_upd += 1
            # GNSS fixes valid in (t_{i-1}, t_i]: the state at t_i, position and velocity
            # interpolated back to the fix time (docs/filter.md, "GNSS")
            while j_fix < n_fix and fix_t[j_fix] <= t_s[i] + 1e-9:
                s = 1.0
                if i > 0:
                    s = (fix_t[j_fix] - t_s[i - 1]) / (t_s[i] - t_s[i - 1])
                    s = min(max(s, 0.0), 1.0)
                lat = prev[0] + s * (state[0] - prev[0]) if i > 0 else state[0]
                alt = prev[2] + s * (state[2] - prev[2]) if i > 0 else state[2]
                lon = state[1]
                if i > 0:
                    lon = prev[1] + s * (state[1] - prev[1])
                r_east, r_north = radii_m(lat)
                # antenna offset d = L^T l and its velocity C (omega_rel x l)
                d0 = L[0, 0] * lever_arm[0] + L[1, 0] * lever_arm[1] + L[2, 0] * lever_arm[2]
                d1 = L[0, 1] * lever_arm[0] + L[1, 1] * lever_arm[1] + L[2, 1] * lever_arm[2]
                d2 = L[0, 2] * lever_arm[0] + L[1, 2] * lever_arm[1] + L[2, 2] * lever_arm[2]
                k_prev = i - 1 if i > 0 else 0
                cl = np.cos(state[0])
                sl = np.sin(state[0])
                _corrected(omega_radps, f_mps2, k_prev, bias, i_gg, i_ga, i_sf, i_ma, wc)
                wr0 = wc[0] - (L[0, 1] * u * cl + L[0, 2] * u * sl)
                wr1 = wc[1] - (L[1, 1] * u * cl + L[1, 2] * u * sl)
                wr2 = wc[2] - (L[2, 1] * u * cl + L[2, 2] * u * sl)
                c0 = wr1 * lever_arm[2] - wr2 * lever_arm[1]
                c1 = wr2 * lever_arm[0] - wr0 * lever_arm[2]
                c2 = wr0 * lever_arm[1] - wr1 * lever_arm[0]
                e0 = L[0, 0] * c0 + L[1, 0] * c1 + L[2, 0] * c2
                e1 = L[0, 1] * c0 + L[1, 1] * c1 + L[2, 1] * c2
                e2 = L[0, 2] * c0 + L[1, 2] * c1 + L[2, 2] * c2
                y[0] = (lon - fix_pos[j_fix, 1]) * (r_east + alt) * np.cos(lat) + d0
                y[1] = (lat - fix_pos[j_fix, 0]) * (r_north + alt) + d1
                y[2] = alt - fix_pos[j_fix, 2] + d2
                has_vel = not np.isnan(fix_vel[j_fix, 0])
                m = 6 if has_vel else 3
                Hm = H[:m]
                Hm[:, :] = 0.0
                Rm = R[:m, :m]
                Rm[:, :] = 0.0
                for k in range(3):
                    Hm[k, k] = 1.0
                _skew(d0, d1, d2, Hm, 0, 6)
                Rm[0, 0] = fix_sigma[j_fix, 0] ** 2
                Rm[1, 1] = fix_sigma[j_fix, 0] ** 2
                Rm[2, 2] = fix_sigma[j_fix, 1] ** 2
                if has_vel:
                    for k in range(3):
                        v_k = state[3 + k]
                        if i > 0:
                            v_k = prev[3 + k] + s * (state[3 + k] - prev[3 + k])
                        Hm[3 + k, 3 + k] = 1.0
                        Rm[3 + k, 3 + k] = fix_sigma[j_fix, 2] ** 2
                        y[3 + k] = v_k - fix_vel[j_fix, k]
                    y[3] += e0
                    y[4] += e1
                    y[5] += e2
                    _skew(e0, e1, e2, Hm, 3, 6)
                nis, gated = _measure(
                    P,
                    Hm,
                    Rm,
                    y[:m],
                    gates[m],
                    xhat,
                    x,
                    work,
                    upd_white[n_upd],
                )
                upd_t[n_upd] = fix_t[j_fix]
                upd_kind[n_upd] = KIND_GNSS
                upd_nis[n_upd] = nis
                upd_dof[n_upd] = m
                upd_gated[n_upd] = gated
                n_upd += 1
                j_fix += 1
            # the altimeter's height (the baro modes), its bias a state of its own
            if i_alt >= 0 and i > n_align:
                Hm = H[:1]
                Hm[:, :] = 0.0
                Rm = R[:1, :1]
                Hm[0, 2] = 1.0
                Hm[0, i_alt] = 1.0
                Rm[0, 0] = alt_sigma_m**2
                y[0] = state[2] + bias[i_alt - 9] - altimeter_m[i]
                nis, gated = _measure(P, Hm, Rm, y[:1], gates[1], xhat, x, work, upd_white[n_upd])
                upd_t[n_upd] = t_s[i]
                upd_kind[n_upd] = KIND_ALTIMETER
                upd_nis[n_upd] = nis
                upd_dof[n_upd] = 1
                upd_gated[n_upd] = gated
                n_upd += 1
            # zero velocity after the alignment while still
            still = False
            if i > n_align and count > 0:
                speed = np.sqrt(state[3] ** 2 + state[4] ** 2 + state[5] ** 2)
                cl = np.cos(state[0])
                sl = np.sin(state[0])
                rate = 0.0
                for r in range(3):
                    e = wsum[r] / span - (L[r, 1] * u * cl + L[r, 2] * u * sl)
                    rate += e * e
                horizontal = np.sqrt(fn[0] ** 2 + fn[1] ** 2)
                still = (
                    speed < STILL_SPEED_MPS
                    and np.sqrt(rate) < STILL_RATE_RADPS
                    and horizontal < STILL_FORCE_MPS2
                )
            if still and i > 0:
                Hm = H[:3]
                Hm[:, :] = 0.0
                Rm = R[:3, :3]
                Rm[:, :] = 0.0
                for k in range(3):
                    Hm[k, 3 + k] = 1.0
                    Rm[k, k] = zupt_sigma_mps**2
                    y[k] = state[3 + k]
                nis, gated = _measure(
                    P,
                    Hm,
                    Rm,
                    y[:3],
                    gates[3],
                    xhat,
                    x,
                    work,
                    upd_white[n_upd],
                )
                upd_t[n_upd] = t_s[i]
                upd_kind[n_upd] = KIND_ZUPT
                upd_nis[n_upd] = nis
                upd_dof[n_upd] = 3
                upd_gated[n_upd] = gated
                n_upd += 1
            if i == n_align and n_align > 0:
                _levelling_mix(P)
            # the estimate fed back after the point's updates (after the alignment's end)
            if feedback_on:
                _reset_covariance(P, xhat, work)
                _feedback(xhat, state, a_z, a_x, L, bias, rot, tmp)
                for k in range(nx):
                    xsum[k] += xhat[k]
                    xhat[k] = 0.0
            grid_index[n_grid] = i
            _copy2(P, grid_P[n_grid])
            _copy1(xsum, grid_x[n_grid])
            _copy1(xhat, grid_xr[n_grid])
            copy_into(L, grid_L[n_grid])
            for k in range(nb):
                grid_bias[n_grid, k] = bias[k]
            n_grid += 1
            span = 0.0
            count = 0
            fn[:] = 0.0
            wsum[:] = 0.0
            fsum[:] = 0.0
            C[:, :] = 0.0
        psi, theta, gamma = angles_of(L)
        for k in range(6):
            out[i, k] = state[k]
        out[i, 6] = psi
        out[i, 7] = theta
        out[i, 8] = gamma
        if i == n - 1:
            break
        # the estimates in effect for this interval (after the updates)
        h = dt_s[i]
        _corrected(omega_radps, f_mps2, i, bias, i_gg, i_ga, i_sf, i_ma, wc)
        w0, w1, w2, f0, f1, f2 = wc[0], wc[1], wc[2], wc[3], wc[4], wc[5]
        for r in range(3):
            fn[r] += (L[0, r] * f0 + L[1, r] * f1 + L[2, r] * f2) * h
            for k in range(3):
                C[r, k] += L[k, r]
        wsum[0] += w0 * h
        wsum[1] += w1 * h
        wsum[2] += w2 * h
        fsum[0] += f0 * h
        fsum[1] += f1 * h
        fsum[2] += f2 * h
        span += h
        count += 1
        if i < n_align:
            continue  # at rest: the state stays, the attitude with it (fine alignment)
        n1, n2, n3, m1, m2, m3 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if lookahead:
            h_n = dt_s[i + 1]
            _corrected(omega_radps, f_mps2, i + 1, bias, i_gg, i_ga, i_sf, i_ma, wn)
            n1, n2, n3 = wn[0] * h_n, wn[1] * h_n, wn[2] * h_n
            m1, m2, m3 = wn[3] * h_n, wn[4] * h_n, wn[5] * h_n
        for k in range(6):
            prev[k] = state[k]
        precise_step(
            state,
            a_z,
            a_x,
            L,
            rot,
            tmp,
            w0 * h,
            w1 * h,
            w2 * h,
            f0 * h,
            f1 * h,
            f2 * h,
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
            no_baro_loop,
            0.0,
            0.0,
            0.0,
            0.0,
        )
        attitude_into(a_z, a_x, L)
    return n_grid, n_upd
