"""GNSS fixes made from a flight (the ``gnss`` command; ``fly`` for a scenario's ``gnss:``
block): the antenna's position and Earth-relative velocity from ``truth.csv`` and the ideal
``imu.txt``, with the receiver's errors of sensors.gnss.GnssSettings (docs/algorithms.md,
"GNSS from the flight").

Receiver times t_k = t_0 + k / rate_hz from the log's first sample t_0 to its last; a fix
time-tagged t_k describes the antenna at t_v = t_k - latency_s (fixes with t_v before t_0 are
not made), so receiver times need not fall on IMU samples. The IMU's state at t_v between
samples i and i + 1: position by the cubic Hermite interpolation of its values and rates
(dphi/dt = V_N/(R_N + h), dlambda/dt = V_E/((R_E + h) cos phi), dh/dt = V_U, eq. 3.15), whose
error is of order jerk dt^4 / 384 (micrometres); velocity and angles linear (the angles
unwrapped); the rate of sample i, the mean over [t_i, t_{i+1}].

The antenna at lever arm l (instrument axes) from the IMU: offset d = L^T l in geographic axes
(L of eq. 2.2 maps geographic to instrument axes), position (phi + d_N/(R_N + h),
lambda + d_E/((R_E + h) cos phi), h + d_U) to first order in |d|/R (error |d|^2/R, 1e-6 m for
a few metres); Earth-relative velocity v + L^T((omega_z - L u_x) x l) with omega_z the
absolute rate in instrument axes, u_x the Earth rate: the body's rate relative to the Earth
turning the lever arm (the usual cross product, not eq. 3.4's hat).

Errors, in geographic axes at the antenna: white position N(0, sigma) (horizontal, vertical),
a first-order Gauss-Markov position error per axis (exact discretisation, its steady law at
t_0), outliers (each fix with probability outlier_rate displaced outlier_m along a direction
drawn uniformly on the sphere), white velocity N(0, vel_sigma). Outages remove fixes after the
errors are drawn, so the Gauss-Markov error runs on through them. Random draws: SeedSequence
(seed) spawns five streams, Generator(PCG64) each, in the order of STREAMS: white position
standard_normal((n, 3)); white velocity standard_normal((n, 3)); Markov standard_normal(3)
(the initial state) then standard_normal((n - 1, 3)); outlier chance random(n); outlier
direction standard_normal((n, 3)). A term whose settings are zero draws nothing; each term has
its own stream, so changing one never changes another's realisation.
"""

import numpy as np
import pandas as pd

from ins_sim.constants import EARTH_RATE_RADPS
from ins_sim.exceptions import InputError
from ins_sim.files import tables
from ins_sim.files.runs import gnss_file_name
from ins_sim.nav.attitude import attitude_matrix
from ins_sim.nav.earth import earth_rate_enu_radps, radii_m
from ins_sim.sensors.error_model import seed_sequence
from ins_sim.sensors.gnss import markov_step, record

STREAMS = ("white position", "white velocity", "markov", "outlier chance", "outlier direction")
COLUMNS = ("t_s", "lat_deg", "lon_deg", "alt_m", "v_east_mps", "v_north_mps", "v_up_mps")
"""The columns the simulation writes (docs/formats.md, "GNSS fixes"); the per-row sigmas of
the format are left out, the settings are in run.json (gnss.NAME)."""
DECIMALS = {c: tables.DECIMALS[c] for c in COLUMNS}
"""As truth.csv: 0.1 ms, 1e-10 deg (11 um), 0.1 mm, 1 um/s."""
TIME_DECIMALS = 4


def receiver_times(t_s, rate_hz, latency_s):
    """(tags, validity times) of the fixes over a log of sample times ``t_s``: tags
    t_0 + k / rate_hz (rounded to 0.1 ms, the files' resolution) up to the last sample,
    validity tag - latency_s, only those whose validity is not before t_0."""
    t0, t1 = float(t_s[0]), float(t_s[-1])
    n = int(np.floor((t1 - t0) * rate_hz + 1e-9)) + 1
    tags = np.round(t0 + np.arange(n) / rate_hz, TIME_DECIMALS)
    valid = tags - latency_s
    keep = valid >= t0 - 1e-9
    return tags[keep], np.maximum(valid[keep], t0)


def _hermite(y0, y1, d0, d1, h, s):
    """Cubic Hermite interpolation at fraction s of an interval h (values y, rates d)."""
    s2, s3 = s * s, s * s * s
    return (
        (2 * s3 - 3 * s2 + 1) * y0
        + (s3 - 2 * s2 + s) * h * d0
        + (-2 * s3 + 3 * s2) * y1
        + (s3 - s2) * h * d1
    )


def _rates(lat, alt, v):
    """(dphi/dt, dlambda/dt, dh/dt) of eq. 3.15, rad/s and m/s."""
    r_east, r_north = radii_m(lat)
    return v[:, 1] / (r_north + alt), v[:, 0] / ((r_east + alt) * np.cos(lat)), v[:, 2]


def imu_states(truth, log, t_v):
    """The IMU's state at the times t_v (within the log): latitude, longitude (rad), height
    (m), velocity East, North, Up (m/s), attitude matrices L (n, 3, 3) and the absolute rate
    omega_z (n, 3) in rad/s (interpolation of the module docstring)."""
    t = truth["t_s"].to_numpy(dtype=np.float64)
    if len(t) != len(log.t_s) or not np.array_equal(tables.time_keys(t), tables.time_keys(log.t_s)):
        raise InputError("truth.csv", "does not have the log's sample times")
    i = np.clip(np.searchsorted(t, t_v, side="right") - 1, 0, len(t) - 2)
    h = t[i + 1] - t[i]
    s = (t_v - t[i]) / h
    lat = np.radians(truth["lat_deg"].to_numpy(dtype=np.float64))
    lon = np.radians(truth["lon_deg"].to_numpy(dtype=np.float64))
    alt = truth["alt_m"].to_numpy(dtype=np.float64)
    v = truth[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy(dtype=np.float64)
    d_lat, d_lon, d_alt = _rates(lat, alt, v)
    out_lat = _hermite(lat[i], lat[i + 1], d_lat[i], d_lat[i + 1], h, s)
    out_lon = _hermite(lon[i], lon[i + 1], d_lon[i], d_lon[i + 1], h, s)
    out_alt = _hermite(alt[i], alt[i + 1], d_alt[i], d_alt[i + 1], h, s)
    out_v = v[i] + (v[i + 1] - v[i]) * s[:, None]
    angles = np.unwrap(
        np.radians(truth[["psi_deg", "theta_deg", "gamma_deg"]].to_numpy(dtype=np.float64)),
        axis=0,
    )
    a = angles[i] + (angles[i + 1] - angles[i]) * s[:, None]
    L = attitude_matrix(a[:, 0], a[:, 1], a[:, 2])
    omega = np.radians(log.omega_dps[i])
    return out_lat, out_lon, out_alt, out_v, L, omega


def antenna(lat, lon, alt, v, L, omega_z, lever_arm_m):
    """(lat, lon rad, alt m, velocity (n, 3) m/s) of the antenna at ``lever_arm_m``
    (instrument axes) from the IMU (module docstring)."""
    arm = np.asarray(lever_arm_m, dtype=float)
    d = np.einsum("nji,j->ni", L, arm)  # L^T l
    r_east, r_north = radii_m(lat)
    lat_a = lat + d[:, 1] / (r_north + alt)
    lon_a = lon + d[:, 0] / ((r_east + alt) * np.cos(lat))
    u_z = np.einsum("nij,nj->ni", L, earth_rate_enu_radps(lat, EARTH_RATE_RADPS))
    turning = np.cross(omega_z - u_z, arm)
    v_a = v + np.einsum("nji,nj->ni", L, turning)
    return lat_a, lon_a, alt + d[:, 2], v_a


def _streams(seed, where):
    sequence = seed_sequence(seed, where)
    return [np.random.Generator(np.random.PCG64(s)) for s in sequence.spawn(len(STREAMS))]


def position_errors_enu_m(settings, n, dt_s, rngs):
    """(n, 3) position errors East, North, Up (m) of n fixes dt_s apart: white, Gauss-Markov
    and outliers, drawn from the streams ``rngs`` (module docstring)."""
    white, _, markov, chance, direction = rngs
    sigma = np.array([settings.sigma_m[0], settings.sigma_m[0], settings.sigma_m[1]])
    errors = np.zeros((n, 3))
    if sigma.any():
        errors += sigma * white.standard_normal((n, 3))
    steady = np.array(
        [settings.markov_sigma_m[0], settings.markov_sigma_m[0], settings.markov_sigma_m[1]]
    )
    if steady.any():
        x = steady * markov.standard_normal(3)
        kicks = markov.standard_normal((max(n - 1, 0), 3))
        steps = [markov_step(sk, settings.markov_tau_s, dt_s) for sk in steady]
        a = np.array([p[0] for p in steps])
        b = np.array([p[1] for p in steps])
        path = np.empty((n, 3))
        path[0] = x
        for k in range(1, n):
            x = a * x + b * kicks[k - 1]
            path[k] = x
        errors += path
    if settings.outlier_rate > 0.0 and settings.outlier_m > 0.0:
        hit = chance.random(n) < settings.outlier_rate
        u = direction.standard_normal((n, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        errors += settings.outlier_m * u * hit[:, None]
    return errors


def simulate(truth, log, settings, seed, where="truth.csv"):
    """The fixes (a DataFrame of COLUMNS) of a receiver with GnssSettings ``settings`` on the
    flight of ``truth`` (truth.csv) and its ideal ImuLog ``log``, drawn from ``seed`` (an int,
    a tuple of ints or a SeedSequence)."""
    rate_hz = 1.0 / float(np.median(np.diff(log.t_s)))
    if settings.rate_hz > rate_hz * (1.0 + 1e-9):
        raise InputError(
            where, f"GNSS rate {settings.rate_hz:g} Hz is above the log's {rate_hz:g} Hz"
        )
    tags, t_v = receiver_times(log.t_s, settings.rate_hz, settings.latency_s)
    lat, lon, alt, v, L, omega = imu_states(truth, log, t_v)
    lat, lon, alt, v = antenna(lat, lon, alt, v, L, omega, settings.lever_arm_m)
    rngs = _streams(seed, where)
    n = len(tags)
    err = position_errors_enu_m(settings, n, 1.0 / settings.rate_hz, rngs)
    if settings.vel_sigma_mps > 0.0:
        v = v + settings.vel_sigma_mps * rngs[1].standard_normal((n, 3))
    r_east, r_north = radii_m(lat)
    lat, lon = lat + err[:, 1] / (r_north + alt), lon + err[:, 0] / ((r_east + alt) * np.cos(lat))
    alt = alt + err[:, 2]
    keep = ~settings.in_outage(tags - float(log.t_s[0]))
    frame = pd.DataFrame(
        {
            "t_s": tags,
            "lat_deg": np.degrees(lat),
            "lon_deg": np.degrees(lon),
            "alt_m": alt,
            "v_east_mps": v[:, 0],
            "v_north_mps": v[:, 1],
            "v_up_mps": v[:, 2],
        }
    )
    frame = frame[keep].reset_index(drop=True)
    if len(frame) == 0:
        raise InputError(where, "the GNSS settings leave no fix (outages over the whole log?)")
    return frame


def named_fixes(truth, log, named, seed):
    """[(name, fixes, run.json entry)] of the (name, GnssSettings) ``named`` (a scenario's
    ``gnss:`` block), all drawn with ``seed``."""
    out = []
    for name, settings in named:
        file_name = gnss_file_name(name)
        out.append((name, simulate(truth, log, settings, seed), record(settings, seed, file_name)))
    return out
