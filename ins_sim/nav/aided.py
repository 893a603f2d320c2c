"""Aided navigation (docs/filter.md): an error-state extended Kalman filter with feedback on
the precise strapdown method (nav.precise), GNSS position and velocity updates at their own
times with the antenna's lever arm and latency, a chi^2 innovation gate, zero-velocity
updates while the aircraft stands still, the Kalman fine alignment over the alignment
interval (zero-velocity and zero-rate updates from the manual's analytic alignment, eqs.
3.1-3.3) and a Rauch-Tung-Striebel smoother over the stored covariance grid.

Frames as everywhere inside: geographic East, North, Up; L maps geographic to instrument
axes; the angles are the manual's (psi toward West). The compiled loop is nav.filter_kernel.
"""

from dataclasses import asdict, dataclass, replace

import numpy as np
import pandas as pd
from numba import njit
from scipy.stats import chi2

from ins_sim.constants import DEG_RAD, HOUR_S, IMU_RATE_HZ, PPM, SQRT_HOUR_S
from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import checks
from ins_sim.files.imu_log import ImuLog
from ins_sim.files.tables import NAV_COLUMNS
from ins_sim.nav.alignment import align, check_stationary
from ins_sim.nav.attitude import (
    angles_of,
    attitude_angles,
    attitude_matrix,
    matmul_into,
    matrix_into,
    rotation_exp_into,
)
from ins_sim.nav.config import Init, Method, NavigatorConfig
from ins_sim.nav.earth import gravity_manual_mps2, radii_m
from ins_sim.nav.filter_kernel import (
    KIND_ALTIMETER,
    KIND_GNSS,
    KIND_LEVEL,
    KIND_ZERO_RATE,
    KIND_ZUPT,
    MISALIGNED,
    filter_kernel,
)
from ins_sim.nav.navigator import Navigation, alignment_samples
from ins_sim.nav.precise import CONING, start_state
from ins_sim.nav.start import StartPoint, check_start, truth_start
from ins_sim.sensors.error_model import SensorErrors, errors_to_mapping

SIGMA_COLUMNS = (
    "t_s",
    "sigma_north_m",
    "sigma_east_m",
    "sigma_up_m",
    "sigma_v_east_mps",
    "sigma_v_north_mps",
    "sigma_v_up_mps",
    "sigma_psi_arcmin",
    "sigma_theta_arcmin",
    "sigma_gamma_arcmin",
)
"""The filter's one-sigma errors under the names of errors.csv, prefixed ``sigma_``."""
KINDS = {
    KIND_GNSS: "gnss",
    KIND_ZUPT: "zupt",
    KIND_ZERO_RATE: "zero_rate",
    KIND_LEVEL: "level",
    KIND_ALTIMETER: "altimeter",
}
MIN_ALTIMETER_SIGMA_M = 0.01
"""The altimeter update's sigma when its noise is set to zero (its heights' 1 cm digits)."""
GATE_PROBABILITY = 1.0 - 1e-5
"""An update whose NIS is above this quantile of chi^2(dof) is rejected: a consistent filter
rejects one good fix in 1e5."""
DEFAULT_STEP_S = 1.0
"""The covariance sub-grid (docs/filter.md, "Discretisation"): a point every second and at
every update."""
ZUPT_SIGMA_MPS = 0.01
"""Noise of a zero-velocity update: the sway of a parked aircraft, m/s."""
ALIGN_TILT_SIGMA_RAD = 1.0 * DEG_RAD
ALIGN_HEADING_SIGMA_RAD = 30.0 * DEG_RAD
"""The fine alignment's prior about the analytic alignment: broad, so that its result is the
zero-velocity and zero-rate updates' (docs/filter.md, "Fine alignment")."""
START_SIGMA_M = 0.1
START_SIGMA_MPS = 0.01
"""Prior of the position (the start point is given) and velocity (at rest) at the start."""
TRUTH_SIGMA = (1e-3, 1e-4, 1e-6)
"""Prior of position (m), velocity (m/s) and attitude (rad) when starting from the truth."""


@dataclass(frozen=True)
class GnssNoise:
    """What the filter assumes of the GNSS fixes: white position errors, one sigma horizontal
    per axis and vertical (m), white velocity errors per axis (m/s), the antenna's lever arm
    from the IMU in instrument axes (m), and the latency (a fix tagged t_s describes t_s -
    latency_s). A fix's own sigma columns override the sigmas."""

    sigma_h_m: float
    sigma_v_m: float
    vel_sigma_mps: float
    lever_arm_m: tuple = (0.0, 0.0, 0.0)
    latency_s: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        for key, unit in (("sigma_h_m", "m"), ("sigma_v_m", "m"), ("vel_sigma_mps", "m/s")):
            value = checks.number(getattr(self, key), Parameter(key), None, unit, 0.0, 1e4)
            if not value > 0.0:
                raise InputError(Parameter(key), f"expected a positive sigma in {unit}, found 0")
            set_(self, key, value)
        arm = checks.vector(self.lever_arm_m, Parameter("lever_arm_m"), "lever_arm_m", "m")
        for x in arm:
            checks.number(x, Parameter("lever_arm_m"), None, "m", -100.0, 100.0)
        set_(self, "lever_arm_m", arm)
        set_(
            self,
            "latency_s",
            checks.number(self.latency_s, Parameter("latency_s"), None, "s", 0.0, 10.0),
        )


@dataclass(frozen=True)
class FilterSettings:
    """The filter's models: the IMU's errors (SensorErrors: the process noise and the bias
    priors), the GNSS fixes' noise, whether to smooth, and the covariance sub-grid step (s)."""

    errors: SensorErrors
    gnss: GnssNoise
    smooth: bool = False
    step_s: float = DEFAULT_STEP_S

    def __post_init__(self):
        if not isinstance(self.errors, SensorErrors):
            raise InputError(Parameter("imu_model"), "expected sensors.error_model.SensorErrors")
        if not isinstance(self.gnss, GnssNoise):
            raise InputError(Parameter("gnss"), "expected nav.aided.GnssNoise")
        if not isinstance(self.smooth, bool):
            raise InputError(Parameter("smooth"), f"expected True or False, found {self.smooth}")
        object.__setattr__(
            self, "step_s", checks.number(self.step_s, Parameter("step_s"), None, "s", 1e-3, 60.0)
        )

    def settings(self):
        """The settings as run.json records them."""
        gnss = asdict(self.gnss)
        gnss["lever_arm_m"] = list(self.gnss.lever_arm_m)
        return {
            "imu_model": errors_to_mapping(self.errors),
            "gnss": gnss,
            "smooth": self.smooth,
            "step_s": self.step_s,
            "gate_probability": GATE_PROBABILITY,
        }


@dataclass(frozen=True)
class AidedNavigation:
    """The aided navigator's result.

    navigation: the filtered states (nav.navigator.Navigation, from the end of alignment on);
    sigma: SIGMA_COLUMNS at the covariance grid's points (from the log's start: the rows
    before the end of alignment are the fine alignment); biases: t_s, the bias estimates and
    their sigma per instrument axis (gyro deg/h, accelerometer m/s^2: the units of
    SensorErrors); updates: t_s, kind (gnss, zupt; zero_rate and level in the alignment),
    nis, dof, gated;
    smoothed, smoothed_sigma: the smoother's (None without ``smooth``); covariance (m, 9, 9):
    the covariance of the errors (position East, North, Up m, velocity m/s, attitude phi rad,
    docs/filter.md) at sigma's rows, and smoothed_covariance the smoother's; innovations
    (u, 6): each update's innovation whitened by its covariance (unit covariance for a
    consistent filter; NaN past its dof), in the rows of ``updates``."""

    navigation: Navigation
    sigma: pd.DataFrame
    biases: pd.DataFrame
    updates: pd.DataFrame
    smoothed: Navigation | None = None
    smoothed_sigma: pd.DataFrame | None = None
    covariance: np.ndarray | None = None
    smoothed_covariance: np.ndarray | None = None
    innovations: np.ndarray | None = None


def _noise_model(errors):
    """(noise (4, 3), gyro GM sigma, accel GM sigma, their taus, bias prior variances (6,))
    in SI units from SensorErrors (docs/filter.md, "Process noise")."""
    a = np.asarray
    noise = np.stack(
        [
            a(errors.gyro_arw_dprh, float) * DEG_RAD / SQRT_HOUR_S,
            a(errors.accel_vrw_mpsrh, float) / SQRT_HOUR_S,
            a(errors.gyro_rrw_dphrh, float) * DEG_RAD / (HOUR_S * SQRT_HOUR_S),
            a(errors.accel_rrw_mps2rh, float) / SQRT_HOUR_S,
        ]
    )
    gm_g = a(errors.gyro_bias_instability_dph, float) * DEG_RAD / HOUR_S
    gm_a = a(errors.accel_bias_instability_mps2, float)
    tau_g = np.where(gm_g > 0.0, a(errors.gyro_bias_time_s, float), 1.0)
    tau_a = np.where(gm_a > 0.0, a(errors.accel_bias_time_s, float), 1.0)
    prior = np.concatenate(
        [
            (a(errors.gyro_turn_on_bias_dph) ** 2 + a(errors.gyro_bias_dph) ** 2)
            * (DEG_RAD / HOUR_S) ** 2,
            a(errors.accel_turn_on_bias_mps2) ** 2 + a(errors.accel_bias_mps2) ** 2,
        ]
    )
    return noise, gm_g, gm_a, tau_g, tau_a, prior


def _calibration_priors(errors):
    """Prior variances of the scale-factor errors (6,: gyro z1-z3, accelerometer;
    dimensionless) and of the misalignments (12,: gyro then accelerometer, MISALIGNED's
    elements; rad^2): the settings' magnitudes, as data sheets give them (sensors.presets),
    taken as one sigma of a random constant (docs/filter.md, "Process noise")."""
    scale = np.concatenate(
        [np.asarray(errors.gyro_scale_factor_ppm), np.asarray(errors.accel_scale_factor_ppm)]
    )
    rows, cols = np.array(MISALIGNED).T
    mis = np.concatenate(
        [
            np.asarray(errors.gyro_misalignment_rad)[rows, cols],
            np.asarray(errors.accel_misalignment_rad)[rows, cols],
        ]
    )
    return (scale * PPM) ** 2, mis**2


@dataclass(frozen=True)
class StateLayout:
    """Where the optional states sit (docs/filter.md, "State"): after the 15 of every filter,
    the gyro and accelerometer Gauss-Markov biases, the scale-factor errors, the
    misalignments, then the altimeter's bias; -1 for a block the model does not have."""

    nx: int
    i_gg: int
    i_ga: int
    i_sf: int
    i_ma: int
    i_alt: int

    @classmethod
    def of(cls, errors, aided):
        """The layout for SensorErrors ``errors`` (a block is carried when any of its
        settings is nonzero) and a baro mode (``aided``: the altimeter's bias)."""
        a = np.asarray
        sizes = {
            "i_gg": 3 * bool(a(errors.gyro_bias_instability_dph).any()),
            "i_ga": 3 * bool(a(errors.accel_bias_instability_mps2).any()),
            "i_sf": 6
            * bool(a(errors.gyro_scale_factor_ppm).any() or a(errors.accel_scale_factor_ppm).any()),
            "i_ma": 12
            * bool(a(errors.gyro_misalignment_rad).any() or a(errors.accel_misalignment_rad).any()),
            "i_alt": int(aided),
        }
        index = {}
        nx = 15
        for name, size in sizes.items():
            index[name] = nx if size else -1
            nx += size
        return cls(nx=nx, **index)

    def calibration_columns(self):
        """(column of filter-NAME.csv, state index, scale from SI) of the scale-factor
        (ppm) and misalignment (rad) states."""
        out = []
        if self.i_sf >= 0:
            for k, sensor in enumerate(("gyro", "gyro", "gyro", "accel", "accel", "accel")):
                out.append((f"{sensor}_scale_factor_z{k % 3 + 1}_ppm", self.i_sf + k, 1.0 / PPM))
        if self.i_ma >= 0:
            for k in range(12):
                sensor = "gyro" if k < 6 else "accel"
                i, j = MISALIGNED[k % 6]
                out.append((f"{sensor}_misalignment_z{i + 1}z{j + 1}_rad", self.i_ma + k, 1.0))
        return out


def _fix_arrays(fixes, gnss, t_first_s, where):
    """Validity times, positions (rad, m), velocities (NaN: none) and sigmas of the fixes
    valid after t_first_s."""
    t_v = fixes["t_s"].to_numpy(dtype=float) - gnss.latency_s
    if len(t_v) > 1 and not (np.diff(t_v) > 0.0).all():
        raise InputError(where, "GNSS fixes must come in increasing time")
    keep = t_v > t_first_s + 1e-9
    n = int(keep.sum())
    pos = np.stack(
        [
            np.radians(fixes["lat_deg"].to_numpy(dtype=float)),
            np.radians(fixes["lon_deg"].to_numpy(dtype=float)),
            fixes["alt_m"].to_numpy(dtype=float),
        ],
        -1,
    )[keep]
    if "v_east_mps" in fixes:
        vel = fixes[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy(dtype=float)[keep]
    else:
        vel = np.full((n, 3), np.nan)
    sigma = np.empty((n, 3))
    for k, (column, default) in enumerate(
        (
            ("sigma_h_m", gnss.sigma_h_m),
            ("sigma_v_m", gnss.sigma_v_m),
            ("sigma_vel_mps", gnss.vel_sigma_mps),
        )
    ):
        sigma[:, k] = fixes[column].to_numpy(dtype=float)[keep] if column in fixes else default
    return np.ascontiguousarray(t_v[keep]), pos, np.ascontiguousarray(vel), sigma


def angle_jacobians(L):
    """J (m, 3, 3) with (psi, theta, gamma)(L_hat) - (psi, theta, gamma)(L) = J phi to first
    order, L = L_hat exp(-[phi x]) (docs/filter.md, "Outputs"), by central differences."""
    eps = 1e-6
    out = np.empty(L.shape[:1] + (3, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = eps
        plus = np.stack(attitude_angles(L @ rotations(e[None])), -1)
        minus = np.stack(attitude_angles(L @ rotations(-e[None])), -1)
        d = np.mod(plus - minus + np.pi, 2.0 * np.pi) - np.pi
        out[:, :, k] = -d / (2.0 * eps)
    return out


def _sigma_frame(t_s, P9, L):
    """SIGMA_COLUMNS from the navigation errors' covariances P9 (m, 9, 9)."""
    J = angle_jacobians(L)
    angles = np.einsum("mij,mjk,mlk->mil", J, P9[:, 6:9, 6:9], J)
    diag = np.sqrt(np.maximum(np.diagonal(P9, axis1=1, axis2=2), 0.0))
    arcmin = np.degrees(np.sqrt(np.maximum(np.diagonal(angles, axis1=1, axis2=2), 0.0))) * 60.0
    return pd.DataFrame(
        {
            "t_s": t_s,
            "sigma_north_m": diag[:, 1],
            "sigma_east_m": diag[:, 0],
            "sigma_up_m": diag[:, 2],
            "sigma_v_east_mps": diag[:, 3],
            "sigma_v_north_mps": diag[:, 4],
            "sigma_v_up_mps": diag[:, 5],
            "sigma_psi_arcmin": arcmin[:, 0],
            "sigma_theta_arcmin": arcmin[:, 1],
            "sigma_gamma_arcmin": arcmin[:, 2],
        }
    )


def _bias_frame(t_s, bias, P, layout):
    """Bias estimates (constant plus Gauss-Markov part) and sigmas in SensorErrors' units,
    the scale-factor (ppm) and misalignment (rad) estimates where the filter carries them,
    then the altimeter's bias (m) in the baro modes."""
    out = {"t_s": t_s}
    for sensor, base, gm, unit, scale in (
        ("gyro", 9, layout.i_gg, "dph", HOUR_S / DEG_RAD),
        ("accel", 12, layout.i_ga, "mps2", 1.0),
    ):
        for k in range(3):
            value = bias[:, base - 9 + k].copy()
            var = P[:, base + k, base + k].copy()
            if gm >= 0:
                value += bias[:, gm - 9 + k]
                var += P[:, gm + k, gm + k] + 2.0 * P[:, base + k, gm + k]
            out[f"{sensor}_bias_z{k + 1}_{unit}"] = value * scale
            out[f"sigma_{sensor}_bias_z{k + 1}_{unit}"] = np.sqrt(np.maximum(var, 0.0)) * scale
    for column, index, scale in layout.calibration_columns():
        out[column] = bias[:, index - 9] * scale
        out[f"sigma_{column}"] = np.sqrt(np.maximum(P[:, index, index], 0.0)) * scale
    if layout.i_alt >= 0:
        out["altimeter_bias_m"] = bias[:, layout.i_alt - 9]
        out["sigma_altimeter_bias_m"] = np.sqrt(np.maximum(P[:, layout.i_alt, layout.i_alt], 0.0))
    return pd.DataFrame(out)


def _smooth(P, Ppred, Phi, x, xp, xr):
    """The RTS smoother over the grid (docs/filter.md, "Smoother"): the smoothed errors s (m,
    nx) of the filter's states after each point's updates and feedback, and their
    covariances; x the corrections fed back at each point, xp the predicted error estimates
    before its updates, xr those left after the feedback (nonzero in the alignment)."""
    m, nx = x.shape
    s = np.zeros((m, nx))
    s[-1] = xr[-1]
    Ps = np.empty_like(P)
    Ps[-1] = P[-1]
    # Phi A_k = I - Qd Ppred^-1: a state that Phi carries unchanged and no noise reaches (a
    # random constant) has the unit row in A, so only the other rows are solved for
    dynamic = np.flatnonzero(
        ~(
            (Phi[1:] == np.eye(nx)[None]).all(axis=(0, 2))
            & (
                np.diagonal(Ppred[1:], axis1=1, axis2=2) == np.diagonal(P[:-1], axis1=1, axis2=2)
            ).all(axis=0)
        )
    )
    # gains A_k = P_k Phi_{k+1}^T Ppred_{k+1}^-1, solved in the scale of Ppred's diagonal
    d = np.sqrt(np.diagonal(Ppred[1:], axis1=1, axis2=2))
    zero = ~(d > 0.0)
    d = np.where(zero, 1.0, d)
    scaled = Ppred[1:] / (d[:, :, None] * d[:, None, :])
    scaled = scaled + np.eye(nx)[None] * zero[:, :, None]
    B = np.matmul(P[:-1][:, dynamic], np.swapaxes(Phi[1:], 1, 2)) / d[:, None, :]
    A = np.linalg.solve(scaled, np.swapaxes(B, 1, 2))
    A = np.swapaxes(A, 1, 2) / d[:, None, :]
    _backward(np.ascontiguousarray(A), dynamic, P, Ppred, x, xp, xr, s, Ps)
    return s, Ps


@njit(cache=True)
def _backward(A, dynamic, P, Ppred, x, xp, xr, s, Ps):
    """The RTS recursion from the last point back: s_k = xr_k + A_k (s_k+1 + x_k+1 -
    xp_k+1), Ps_k = P_k + A_k (Ps_k+1 - Ppred_k+1) A_k^T, with A_k's rows ``dynamic`` (r, nx)
    and unit rows for the other states."""
    m, nx = x.shape
    r = dynamic.shape[0]
    row = np.full(nx, -1)  # a state's row in A, -1 for a unit row
    for q in range(r):
        row[dynamic[q]] = q
    delta = np.empty(nx)
    D = np.empty((nx, nx))
    AD = np.empty((nx, nx))  # (A D) row by row: A's row of the state, or D's own row
    for k in range(m - 2, -1, -1):
        for j in range(nx):
            delta[j] = s[k + 1, j] + x[k + 1, j] - xp[k + 1, j]
        for i in range(nx):
            q = row[i]
            if q < 0:
                s[k, i] = xr[k, i] + delta[i]
            else:
                acc = 0.0
                for j in range(nx):
                    acc += A[k, q, j] * delta[j]
                s[k, i] = xr[k, i] + acc
        for i in range(nx):
            for j in range(nx):
                D[i, j] = Ps[k + 1, i, j] - Ppred[k + 1, i, j]
        for i in range(nx):
            q = row[i]
            if q < 0:
                for j in range(nx):
                    AD[i, j] = D[i, j]
            else:
                for j in range(nx):
                    AD[i, j] = 0.0
                for p in range(nx):
                    a = A[k, q, p]
                    for j in range(nx):
                        AD[i, j] += a * D[p, j]
        # (A D) A^T is symmetric: its upper triangle only
        for i in range(nx):
            for j in range(i, nx):
                q = row[j]
                if q < 0:
                    acc = AD[i, j]
                else:
                    acc = 0.0
                    for p in range(nx):
                        acc += AD[i, p] * A[k, q, p]
                value = P[k, i, j] + acc
                Ps[k, i, j] = value
                Ps[k, j, i] = value


@njit(cache=True)
def _rotations_into(e, out):
    """out[k] = exp(hat(e[k])) = exp(-[e[k] x]) (eq. 3.12) for rotation vectors e (m, 3)."""
    for k in range(e.shape[0]):
        rotation_exp_into(e[k, 0], e[k, 1], e[k, 2], 1.0, out[k])


def rotations(e):
    """exp(-[e x]) (m, 3, 3) of rotation vectors e (m, 3), rad."""
    e = np.ascontiguousarray(e, dtype=float)
    out = np.empty((len(e), 3, 3))
    _rotations_into(e, out)
    return out


@njit(cache=True)
def _corrected_into(table, s, x, grid_rows, out):
    """out[i] = the navigation row table[i] (lat, lon rad, h m, V m/s, psi, theta, gamma rad)
    less the smoothed errors s (m, 9), interpolated from grid point k (after its updates) to
    the next one (before its updates: s + x there, x the corrections fed back)."""
    L = np.empty((3, 3))
    R = np.empty((3, 3))
    M = np.empty((3, 3))
    e = np.empty(9)
    k = 0
    m = grid_rows.shape[0]
    for i in range(table.shape[0]):
        while k < m - 2 and grid_rows[k + 1] <= i:
            k += 1
        if i >= grid_rows[m - 1]:
            for j in range(9):
                e[j] = s[m - 1, j]
        elif i <= grid_rows[k]:
            for j in range(9):
                e[j] = s[k, j]
        else:
            w = (i - grid_rows[k]) / (grid_rows[k + 1] - grid_rows[k])
            for j in range(9):
                e[j] = (1.0 - w) * s[k, j] + w * (s[k + 1, j] + x[k + 1, j])
        lat, alt = table[i, 0], table[i, 2]
        r_east, r_north = radii_m(lat)
        out[i, 0] = lat - e[1] / (r_north + alt)
        out[i, 1] = table[i, 1] - e[0] / ((r_east + alt) * np.cos(lat))
        out[i, 2] = alt - e[2]
        for j in range(3):
            out[i, 3 + j] = table[i, 3 + j] - e[3 + j]
        matrix_into(table[i, 6], table[i, 7], table[i, 8], L)
        rotation_exp_into(e[6], e[7], e[8], 1.0, R)
        matmul_into(L, R, M)
        out[i, 6], out[i, 7], out[i, 8] = angles_of(M)


def _aligned_attitude(log, start, config, fixes, settings, rate_hz, where, altimeter_m, increments):
    """The attitude matrix L at the alignment's end of the fine alignment linearised at the
    analytic alignment: navigate_aided over the alignment alone (its first n_align + 2
    samples and the fixes up to then), once."""
    keep = alignment_samples(config.align_s, rate_hz) + 2
    short = ImuLog(log.t_s[:keep], log.omega_dps[:keep], log.f_mps2[:keep])
    first = navigate_aided(
        short,
        start,
        config,
        fixes[fixes["t_s"].to_numpy() <= short.t_s[-1] + 1e-9],
        replace(settings, smooth=False),
        rate_hz=rate_hz,
        where=where,
        altimeter_m=None if altimeter_m is None else altimeter_m[:keep],
        increments=increments,
        relinearize=False,
    )
    row = first.navigation.frame.iloc[0]
    angles = (np.radians(np.array([row[c]])) for c in ("psi_deg", "theta_deg", "gamma_deg"))
    return attitude_matrix(*angles)[0]


def navigate_aided(
    log,
    start,
    config,
    fixes,
    settings,
    *,
    rate_hz=IMU_RATE_HZ,
    where="IMU log",
    altimeter_m=None,
    truth=None,
    increments="integrating",
    relinearize=True,
):
    """Navigate a log with GNSS fixes through the error-state Kalman filter.

    Parameters
    ----------
    log : files.imu_log.ImuLog
        The IMU log (deg/s, m/s^2, instrument axes).
    start : nav.start.StartPoint
        The start point during the alignment.
    config : nav.config.NavigatorConfig
        Gravity model, start (align: the fine alignment over ``align_s``; truth: from the
        truth at the end of it), lookahead; the step is always the precise method's.
    fixes : DataFrame
        As files.gnss_file.read_gnss returns: t_s, lat_deg, lon_deg, alt_m, optional
        velocity and per-row sigmas.
    settings : FilterSettings
    rate_hz, where, truth, increments
        As nav.navigator.navigate.
    altimeter_m : (n,) array or None
        For the baro modes, the altimeter's heights at every sample time (m): a measurement
        of the height with the altimeter's noise, its constant bias a state (prior sigma the
        altimeter's bias_m).
    relinearize : bool
        With the fine alignment: run it twice, the second time linearised at the attitude the
        first found at the alignment's end (docs/filter.md, "Fine alignment"); False: once,
        linearised at the analytic alignment's.

    Returns
    -------
    AidedNavigation
    """
    if not isinstance(config, NavigatorConfig):
        raise TypeError(f"config must be a nav.config.NavigatorConfig, not {config!r}")
    if not isinstance(settings, FilterSettings):
        raise TypeError(f"settings must be a nav.aided.FilterSettings, not {settings!r}")
    config = replace(config.with_align_s(config.align_or_default_s), method=Method.PRECISE)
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
    n_align = alignment_samples(config.align_s, rate_hz)
    if len(log) < n_align + 2:
        raise InputError(
            where,
            f"the log holds {len(log) / rate_hz:.2f} s, not more than the alignment interval of "
            f"{config.align_s:g} s",
        )
    omega_radps = np.radians(np.asarray(log.omega_dps, dtype=float))
    f_mps2 = np.asarray(log.f_mps2, dtype=float)
    t_all = np.asarray(log.t_s, dtype=float)
    noise, gm_g, gm_a, tau_g, tau_a, prior = _noise_model(settings.errors)
    scale_prior, misalignment_prior = _calibration_priors(settings.errors)
    layout = StateLayout.of(settings.errors, config.aided)
    nx = layout.nx
    i_gg, i_ga, i_sf, i_ma, i_alt = layout.i_gg, layout.i_ga, layout.i_sf, layout.i_ma, layout.i_alt
    P = np.zeros((nx, nx))
    if config.aided:
        P[i_alt, i_alt] = config.altimeter.bias_m**2
    P[9:15, 9:15] = np.diag(prior)
    if i_gg >= 0:
        P[i_gg : i_gg + 3, i_gg : i_gg + 3] = np.diag(gm_g**2)
    if i_ga >= 0:
        P[i_ga : i_ga + 3, i_ga : i_ga + 3] = np.diag(gm_a**2)
    if i_sf >= 0:
        P[i_sf : i_sf + 6, i_sf : i_sf + 6] = np.diag(scale_prior)
    if i_ma >= 0:
        P[i_ma : i_ma + 12, i_ma : i_ma + 12] = np.diag(misalignment_prior)
    if config.init == Init.TRUTH:
        if truth is None:
            raise InputError(
                where, f"{named('init')} truth needs the run's truth.csv beside the log"
            )
        first = n_align
        s0 = truth_start(truth, t_all[n_align], "truth.csv")
        check_start(
            StartPoint(np.degrees(s0.lat_rad), np.degrees(s0.lon_rad), s0.alt_m), "truth.csv"
        )
        L0, v0, lat, lon, alt = s0.L, s0.v_enu_mps, s0.lat_rad, s0.lon_rad, s0.alt_m
        alignment = None
        sp, sv, sa = TRUTH_SIGMA
        P[0:9, 0:9] = np.diag([sp] * 3 + [sv] * 3 + [sa] * 3) ** 2
        forced = 0
    else:
        first = 0
        lat, lon, alt = np.radians(start.lat_deg), np.radians(start.lon_deg), start.alt_m
        problems = check_stationary(
            log.omega_dps[:n_align], f_mps2[:n_align], 1.0 / rate_hz, gravity_manual_mps2(lat, alt)
        )
        if problems:
            raise InputError(
                where, f"alignment interval (first {config.align_s:g} s): {problems[0]}"
            )
        alignment = align(omega_radps[:n_align], f_mps2[:n_align], lat)
        L0, v0 = alignment.L, np.zeros(3)
        if relinearize:
            L0 = _aligned_attitude(
                log, start, config, fixes, settings, rate_hz, where, altimeter_m, increments
            )
        P[0:9, 0:9] = (
            np.diag(
                [START_SIGMA_M] * 3
                + [START_SIGMA_MPS] * 3
                + [ALIGN_TILT_SIGMA_RAD] * 2
                + [ALIGN_HEADING_SIGMA_RAD]
            )
            ** 2
        )
        forced = n_align
    omega = np.ascontiguousarray(omega_radps[first:])
    f = np.ascontiguousarray(f_mps2[first:])
    t = np.ascontiguousarray(t_all[first:])
    dt = np.append(np.diff(t), 1.0 / rate_hz)
    k = max(n_align - 1, 0)  # the sample before the first step, as nav.navigator's
    before = np.concatenate([omega_radps[k], f_mps2[k], [t_all[k + 1] - t_all[k]]])
    state = start_state(lat, lon, alt, np.asarray(v0, float), before)
    fix_t, fix_pos, fix_vel, fix_sigma = _fix_arrays(
        fixes, settings.gnss, float(t[0]), Parameter("gnss")
    )
    grid_n = max(1, int(round(settings.step_s * rate_hz)))
    n = len(t)
    m_max = n // grid_n + len(fix_t) + 3
    u_max = len(fix_t) + 2 * m_max
    gates = np.full(7, np.inf)
    for dof in (1, 3, 6):
        gates[dof] = chi2.ppf(GATE_PROBABILITY, dof)
    smooth = settings.smooth
    out = np.empty((n, 9))
    grid_index = np.empty(m_max, dtype=np.int64)
    grid_P = np.empty((m_max, nx, nx))
    big = (m_max, nx, nx) if smooth else (1, nx, nx)
    grid_Ppred = np.empty(big)
    grid_Phi = np.empty(big)
    grid_x = np.empty((m_max, nx))
    grid_xp = np.empty((m_max, nx))
    grid_xr = np.empty((m_max, nx))
    grid_bias = np.empty((m_max, nx - 9))
    grid_L = np.empty((m_max, 3, 3))
    upd_t = np.empty(u_max)
    upd_kind = np.empty(u_max, dtype=np.int64)
    upd_nis = np.empty(u_max)
    upd_dof = np.empty(u_max, dtype=np.int64)
    upd_gated = np.empty(u_max, dtype=np.bool_)
    upd_white = np.full((u_max, 6), np.nan)
    m, u = filter_kernel(
        omega,
        f,
        dt,
        t,
        np.ascontiguousarray(L0, dtype=float),
        state,
        int(config.gravity),
        bool(config.lookahead),
        CONING if increments == "integrating" else 0.0,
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
        forced,
        fix_t,
        np.ascontiguousarray(fix_pos),
        fix_vel,
        np.ascontiguousarray(fix_sigma),
        np.asarray(settings.gnss.lever_arm_m, dtype=float),
        ZUPT_SIGMA_MPS,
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
        np.ascontiguousarray(altimeter_m, dtype=float)[first:] if config.aided else np.empty(0),
        max(config.altimeter.noise_m, MIN_ALTIMETER_SIGMA_M),
        i_alt,
        smooth,
    )
    rows = grid_index[:m]
    t_grid = t[rows]
    nav_rows = slice(n_align - first, n)

    def frame_of(table):
        full = np.empty((n, len(NAV_COLUMNS)))
        full[:, 0] = t
        full[:, 1:] = table
        for angles in (slice(1, 3), slice(7, 10)):
            np.degrees(full[:, angles], out=full[:, angles])
        return pd.DataFrame(full[nav_rows], columns=list(NAV_COLUMNS)).reset_index(drop=True)

    navigation = Navigation(alignment=alignment, frame=frame_of(out), config=config)
    P_grid = grid_P[:m]
    sigma = _sigma_frame(t_grid, P_grid[:, :9, :9], grid_L[:m])
    # in the alignment the estimate is not yet fed back: the bias is the one in effect less
    # the pending error estimate (_feedback's bias -= x)
    biases = _bias_frame(t_grid, grid_bias[:m] - grid_xr[:m, 9:], P_grid, layout)
    updates = pd.DataFrame(
        {
            "t_s": upd_t[:u],
            "kind": [KINDS[int(k)] for k in upd_kind[:u]],
            "nis": upd_nis[:u],
            "dof": upd_dof[:u],
            "gated": upd_gated[:u],
        }
    )
    smoothed = smoothed_sigma = smoothed_cov = None
    if smooth:
        s, Ps = _smooth(P_grid, grid_Ppred[:m], grid_Phi[:m], grid_x[:m], grid_xp[:m], grid_xr[:m])
        table = np.empty_like(out)
        _corrected_into(
            out, np.ascontiguousarray(s[:, :9]), np.ascontiguousarray(grid_x[:m, :9]), rows, table
        )
        smoothed = Navigation(alignment=alignment, frame=frame_of(table), config=config)
        # the smoothed attitude at the grid points for the angles' Jacobians
        L_s = grid_L[:m] @ rotations(s[:, 6:9])
        smoothed_cov = Ps[:, :9, :9]
        smoothed_sigma = _sigma_frame(t_grid, smoothed_cov, L_s)
    return AidedNavigation(
        navigation=navigation,
        sigma=sigma,
        biases=biases,
        updates=updates,
        smoothed=smoothed,
        smoothed_sigma=smoothed_sigma,
        covariance=P_grid[:, :9, :9].copy(),
        smoothed_covariance=smoothed_cov,
        innovations=upd_white[:u].copy(),
    )
