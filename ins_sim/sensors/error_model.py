"""Sensor errors put into an ideal IMU log, so that one flight serves many studies.

Model of each triad (gyros: rate w in deg/s; accelerometers: specific force f in m/s^2),
instrument axes, after the IMU error model of Groves, *Principles of GNSS, Inertial, and
Multisensor Integrated Navigation Systems*, 2nd ed., section 4.4, without the gyros'
g-sensitivity:

    y~_i = (E + diag(s) + M) y_i + b + b0 + m_i + r_i + n_i,   then quantised,

with s the scale-factor errors, M the misalignment (M[i, j], i != j, is the sensitivity of
axis i to the true input along axis j; zero diagonal), b the constant bias, b0 the turn-on
bias drawn once per run from N(0, sigma0^2), m_i a first-order Gauss-Markov bias (steady
sigma, correlation time T; "bias instability"), r_i a random walk of the bias (rate random
walk K, Allan deviation K sqrt(tau/3)) starting at zero, n_i white noise of density N (angle or
velocity random walk, Allan deviation N/sqrt(tau)).

Sample i of the log holds the MEAN over [t_i, t_i + dt] (docs/formats.md), so n_i, m_i and
r_i are interval means of the continuous processes: white noise gives sigma = N/sqrt(dt)
(IEEE Std 952-1997, annex C), and the Markov and random-walk terms are drawn exactly as the
pair (state at the interval's end, mean over the interval) from their joint Gaussian law,
whatever dt is. dt is the log's mean sample interval.

Quantisation (quantum q of the angle or velocity increment): the increments y~ dt are summed
and the running sum rounded to a multiple of q, as an IMU that outputs increments carries its
remainder; each sample is then an integer number of quanta per dt, and the sum never strays
from the unquantised one by more than q/2.

Random draws, in a documented order so that the bytes are reproducible: SeedSequence(seed)
(seed an int, a tuple of ints such as the Monte Carlo's (S, k), or a SeedSequence) spawns
eight streams, each a numpy Generator(PCG64), one per random term, in the order of
STREAMS. A turn-on stream draws standard_normal(3); a white stream standard_normal((n, 3));
a Markov stream standard_normal(3) (the initial state, stationary) then
standard_normal((n, 3, 2)); a walk stream standard_normal((n, 3, 2)). A term whose settings are
zero on every axis draws nothing, and because every term has its own stream, changing one
term never changes the realisation of another.
"""

import math
from dataclasses import asdict, dataclass, fields

import numpy as np
from numba import njit

from ins_sim.constants import DEG_RAD, HOUR_S, PPM, SQRT_HOUR_S
from ins_sim.exceptions import InputError
from ins_sim.files import checks
from ins_sim.files.imu_log import ImuLog
from ins_sim.sensors.presets import PRESETS

ZERO3 = (0.0, 0.0, 0.0)
ZERO33 = (ZERO3, ZERO3, ZERO3)
STREAMS = (
    "gyro turn-on",
    "gyro white",
    "gyro markov",
    "gyro walk",
    "accel turn-on",
    "accel white",
    "accel markov",
    "accel walk",
)
SERIES_X = 1e-3
"""Below this dt/T the Markov mean's variance uses its series: the closed form loses digits."""


@dataclass(frozen=True)
class SensorErrors:
    """Sensor-error settings, per axis (z1, z2, z3) unless a 3x3 matrix; zero means absent."""

    gyro_bias_dph: tuple = ZERO3
    gyro_turn_on_bias_dph: tuple = ZERO3
    gyro_scale_factor_ppm: tuple = ZERO3
    gyro_misalignment_rad: tuple = ZERO33
    gyro_arw_dprh: tuple = ZERO3
    gyro_bias_instability_dph: tuple = ZERO3
    gyro_bias_time_s: tuple = ZERO3
    gyro_rrw_dphrh: tuple = ZERO3
    gyro_quantum_rad: tuple = ZERO3
    accel_bias_mps2: tuple = ZERO3
    accel_turn_on_bias_mps2: tuple = ZERO3
    accel_scale_factor_ppm: tuple = ZERO3
    accel_misalignment_rad: tuple = ZERO33
    accel_vrw_mpsrh: tuple = ZERO3
    accel_bias_instability_mps2: tuple = ZERO3
    accel_bias_time_s: tuple = ZERO3
    accel_rrw_mps2rh: tuple = ZERO3
    accel_quantum_mps: tuple = ZERO3


DESCRIPTIONS = {
    "gyro_bias_dph": "constant gyro bias, deg/h",
    "gyro_turn_on_bias_dph": "sigma of the gyro bias drawn once per run, deg/h",
    "gyro_scale_factor_ppm": "gyro scale-factor error, ppm",
    "gyro_misalignment_rad": "gyro misalignment matrix, rad (9 values row by row, zero diagonal)",
    "gyro_arw_dprh": "gyro angle random walk (white rate noise density), deg/sqrt(h)",
    "gyro_bias_instability_dph": "gyro Gauss-Markov bias, steady sigma, deg/h",
    "gyro_bias_time_s": "correlation time of the gyro Gauss-Markov bias, s",
    "gyro_rrw_dphrh": "gyro rate random walk, deg/h/sqrt(h)",
    "gyro_quantum_rad": "quantum of the gyro angle increment, rad",
    "accel_bias_mps2": "constant accelerometer bias, m/s^2",
    "accel_turn_on_bias_mps2": "sigma of the accelerometer bias drawn once per run, m/s^2",
    "accel_scale_factor_ppm": "accelerometer scale-factor error, ppm",
    "accel_misalignment_rad": "accelerometer misalignment matrix, rad "
    "(9 values row by row, zero diagonal)",
    "accel_vrw_mpsrh": "accelerometer velocity random walk (white noise density), m/s/sqrt(h)",
    "accel_bias_instability_mps2": "accelerometer Gauss-Markov bias, steady sigma, m/s^2",
    "accel_bias_time_s": "correlation time of the accelerometer Gauss-Markov bias, s",
    "accel_rrw_mps2rh": "accelerometer bias random walk, m/s^2/sqrt(h)",
    "accel_quantum_mps": "quantum of the accelerometer velocity increment, m/s",
}
MATRICES = ("gyro_misalignment_rad", "accel_misalignment_rad")
COUPLING = ("gyro_scale_factor_ppm", "accel_scale_factor_ppm") + MATRICES
"""The scale-factor and misalignment settings."""
SIGNED = ("gyro_bias_dph", "accel_bias_mps2") + COUPLING
"""The settings every run applies as they are (the aided filter takes each as one sigma of a
random constant); every other setting is a sigma, a density, a time or a quantum and may not
be negative."""


def _matrix(value, where, key):
    """A 3x3 matrix given as 9 numbers row by row or as 3 rows of 3."""
    if isinstance(value, (list, tuple)) and not any(isinstance(v, (list, tuple)) for v in value):
        flat = checks.vector(value, where, key, "rad", size=9, axes="the matrix row by row")
        value = [flat[0:3], flat[3:6], flat[6:9]]
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        found = f"{len(value)} rows" if isinstance(value, (list, tuple)) else checks.shown(value)
        raise InputError(
            where,
            f"{key}: expected a 3x3 matrix (9 numbers row by row, or 3 rows of 3), found {found}",
        )
    rows = tuple(checks.vector(row, where, key, "rad", axes="a row of the matrix") for row in value)
    if any(rows[i][i] != 0.0 for i in range(3)):
        raise InputError(
            where, f"{key}: the diagonal must be zero (scale-factor errors are set apart)"
        )
    return rows


def errors_from_mapping(mapping, where, label=None, whole="sensor errors"):
    """SensorErrors from a mapping (run.json, a scenario's YAML, the command line's flags).

    Parameters
    ----------
    mapping : dict
        Keys are the field names of SensorErrors, plus an optional ``preset`` naming the base
        settings (sensors.presets.PRESETS) that the other keys override; vectors are 3
        numbers (axes z1, z2, z3), misalignments 9 numbers row by row or 3 rows of 3.
    where : str or Path
        The file or command that InputError names.
    label : callable or None
        label(key) spells a key in messages (default "key NAME"; the command line passes
        its flag's name).
    whole : str
        How messages name the mapping itself when it is none (run.json's key of it).

    Returns
    -------
    SensorErrors

    Raises
    ------
    InputError
        An unknown key or preset, a vector not of finite numbers, a misalignment that is not
        3x3 with a zero diagonal, a negative sigma, density, time or quantum, or a
        Gauss-Markov sigma without a positive correlation time.
    """
    if not isinstance(mapping, dict):
        raise InputError(
            where,
            f"{whole} should be a mapping of sensor-error settings, found {checks.shown(mapping)}",
        )
    label = label or (lambda key: f"key {key}")
    known = {f.name for f in fields(SensorErrors)}
    values = {}
    preset = mapping.get("preset")
    if preset is not None:
        if not isinstance(preset, str) or preset not in PRESETS:
            raise InputError(
                where,
                f"{label('preset')}: unknown preset {checks.shown(preset)}; expected one of "
                f"{', '.join(PRESETS)}",
            )
        values.update(PRESETS[preset]["errors"])
    for key, value in mapping.items():
        if key == "preset":
            continue
        if key not in known:
            raise InputError(
                where,
                f"unknown key {checks.shown(key)}; expected preset or one of "
                f"{', '.join(sorted(known))}",
            )
        values[key] = value
    parsed = {}
    for key, value in values.items():
        name = label(key)
        unit = key.rpartition("_")[2]
        parsed[key] = (
            _matrix(value, where, name)
            if key in MATRICES
            else checks.vector(value, where, name, unit)
        )
        if key not in SIGNED and min(parsed[key]) < 0.0:
            raise InputError(
                where,
                f"{name}: must not be negative ({DESCRIPTIONS[key]}), found {list(parsed[key])}",
            )
    errors = SensorErrors(**parsed)
    for sensor, unit in (("gyro", "dph"), ("accel", "mps2")):
        sigma = getattr(errors, f"{sensor}_bias_instability_{unit}")
        time_s = getattr(errors, f"{sensor}_bias_time_s")
        for axis in range(3):
            if sigma[axis] > 0.0 and not time_s[axis] > 0.0:
                raise InputError(
                    where,
                    f"{label(sensor + '_bias_time_s')}: axis z{axis + 1} has a Gauss-Markov bias "
                    f"and needs a positive correlation time, found {time_s[axis]}",
                )
    return errors


def errors_to_mapping(errors):
    """The settings as a JSON-ready mapping (lists), read back by errors_from_mapping."""
    return {
        key: [list(row) for row in value] if key in MATRICES else list(value)
        for key, value in asdict(errors).items()
    }


def record(errors, seed, imu_name, preset=None):
    """The run.json entry of a log with sensor errors (run.json: sensor_errors.NAME)."""
    return {
        "imu": imu_name,
        "seed": int(seed),
        "preset": preset,
        "errors": errors_to_mapping(errors),
    }


def recorded_errors(settings, imu_name, path):
    """(NAME, SensorErrors) of the entry of run.json's sensor_errors (``settings``, read from
    ``path``) that records the log ``imu_name``, or None; InputError naming the key of a bad
    entry (errors_from_mapping)."""
    entries = settings.get("sensor_errors")
    for name, entry in (entries or {}).items():
        if not isinstance(entry, dict) or entry.get("imu") != imu_name:
            continue

        def label(key, name=name):
            return f"key sensor_errors.{name}.errors.{key}"

        whole = f"key sensor_errors.{name}.errors"
        return name, errors_from_mapping(entry.get("errors"), path, label=label, whole=whole)
    return None


def markov_coefficients(sigma, time_s, dt_s):
    """Exact discretisation of a first-order Gauss-Markov process over a step dt.

    b' = -b/T + w, E[w w] = q delta, q = 2 sigma^2/T (the steady variance is sigma^2; e.g.
    Brown and Hwang, *Introduction to Random Signals and Applied Kalman Filtering*). The
    pair below follows by integrating the solution over the step. With x = dt/T and
    phi = exp(-x) the state at the step's end is
    phi b + w1 and the mean over the step A b + w2, A = (1 - phi)/x, where
    Var w1 = sigma^2 (1 - phi^2), Cov(w1, w2) = sigma^2 (1 - phi)^2/x,
    Var w2 = 2 sigma^2 (x - (1 - phi)(3 - phi)/2)/x^2 (series 2 sigma^2 (x/3 - x^2/4 + 7x^3/60)).
    Returns per-axis arrays (phi, A, c11, c21, c22) with [w1, w2] = [[c11, 0], [c21, c22]] z.
    """
    sigma = np.asarray(sigma, dtype=float)
    time_s = np.where(sigma > 0.0, np.asarray(time_s, dtype=float), 1.0)
    x = dt_s / time_s
    one_minus_phi = -np.expm1(-x)
    phi = 1.0 - one_minus_phi
    mean_gain = one_minus_phi / x
    var_end = -(sigma**2) * np.expm1(-2.0 * x)
    cov = sigma**2 * one_minus_phi**2 / x
    series = 2.0 * sigma**2 * (x / 3.0 - x**2 / 4.0 + 7.0 * x**3 / 60.0)
    closed = 2.0 * sigma**2 * (x - one_minus_phi * (3.0 - phi) / 2.0) / x**2
    var_mean = np.where(x < SERIES_X, series, closed)
    c11 = np.sqrt(var_end)
    c21 = np.divide(cov, c11, out=np.zeros_like(cov), where=c11 > 0.0)
    c22 = np.sqrt(np.maximum(var_mean - c21**2, 0.0))
    return phi, mean_gain, c11, c21, c22


def walk_coefficients(density, dt_s):
    """The random walk b' = K w (the Markov process as T -> infinity): end state b + w1 and
    mean b + w2 with Var w1 = K^2 dt, Cov = K^2 dt/2, Var w2 = K^2 dt/3."""
    k = np.asarray(density, dtype=float) * math.sqrt(dt_s)
    return np.ones(3), np.ones(3), k, k / 2.0, k / math.sqrt(12.0)


@njit(cache=True)
def _add_markov_means(z, state0, phi, mean_gain, c11, c21, c22, out):
    """out[i, j] += mean over step i of the process of axis j (coefficients per axis)."""
    for j in range(3):
        b = state0[j]
        for i in range(z.shape[0]):
            out[i, j] += mean_gain[j] * b + c21[j] * z[i, j, 0] + c22[j] * z[i, j, 1]
            b = phi[j] * b + c11[j] * z[i, j, 0]


def quantise(y, dt_s, quantum):
    """Samples y (n, 3) as an integrating output with increment quantum ``quantum`` (3,),
    remainder carried: cumulative increments rounded to multiples of the quantum, then
    differenced and divided by the intervals dt_s (n,). Axes with a zero quantum pass."""
    quantum = np.asarray(quantum, dtype=float)
    active = quantum > 0.0
    if not active.any():
        return y
    out = y.copy()
    total = np.cumsum(y[:, active] * dt_s[:, None], axis=0)
    rounded = np.rint(total / quantum[active]) * quantum[active]
    out[:, active] = np.diff(rounded, axis=0, prepend=0.0) / dt_s[:, None]
    return out


def seed_sequence(seed, where="IMU log"):
    """The numpy.random.SeedSequence of a seed: a non-negative int (SeedSequence(seed), as
    always), a tuple of non-negative ints (its entropy; the Monte Carlo's (S, k)), or a
    SeedSequence, copied so that spawning from it leaves the caller's untouched. InputError
    naming ``where`` otherwise."""
    if isinstance(seed, np.random.SeedSequence):
        return np.random.SeedSequence(
            seed.entropy, spawn_key=seed.spawn_key, pool_size=seed.pool_size
        )
    if isinstance(seed, tuple) and seed:
        return np.random.SeedSequence([checks.check_seed(s, where, "seed") for s in seed])
    return np.random.SeedSequence(checks.check_seed(seed, where, "seed"))


def streams_of(seed, where="IMU log"):
    """The eight Generators of STREAMS spawned from seed_sequence(seed)."""
    return [
        np.random.Generator(np.random.PCG64(s))
        for s in seed_sequence(seed, where).spawn(len(STREAMS))
    ]


def _first_draws(errors, streams):
    """The standard normals drawn once per run, first in their streams: {STREAMS name: (3,)}
    for the turn-on biases and the Markov initial states of the active terms."""
    e = errors
    active = {
        "gyro turn-on": e.gyro_turn_on_bias_dph,
        "gyro markov": e.gyro_bias_instability_dph,
        "accel turn-on": e.accel_turn_on_bias_mps2,
        "accel markov": e.accel_bias_instability_mps2,
    }
    return {
        name: streams[STREAMS.index(name)].standard_normal(3)
        for name, sigma in active.items()
        if np.any(sigma)
    }


def drawn_terms(errors, seed):
    """The terms a run draws once, in the settings' units (deg/h, m/s^2), per axis z1..z3:
    {"gyro_turn_on_bias_dph": (3,), "gyro_markov0_dph": (3,), "accel_turn_on_bias_mps2",
    "accel_markov0_mps2"} (the Markov terms' initial states), zeros for absent terms. They are
    the first draws of their streams, so corrupt_log with the same seed draws the same."""
    z = _first_draws(errors, streams_of(seed))
    e = errors
    pairs = (
        ("gyro_turn_on_bias_dph", "gyro turn-on", e.gyro_turn_on_bias_dph),
        ("gyro_markov0_dph", "gyro markov", e.gyro_bias_instability_dph),
        ("accel_turn_on_bias_mps2", "accel turn-on", e.accel_turn_on_bias_mps2),
        ("accel_markov0_mps2", "accel markov", e.accel_bias_instability_mps2),
    )
    return {
        key: np.asarray(sigma) * z[name] if name in z else np.zeros(3) for key, name, sigma in pairs
    }


def _triad(
    y,
    dt_s,
    intervals_s,
    bias,
    turn_on,
    scale,
    misalignment,
    white,
    markov_sigma,
    markov_time_s,
    walk,
    quantum,
    streams,
    first,
):
    """One triad's errors in the log's own units; ``streams`` the four Generators of STREAMS
    and ``first`` its (turn-on, Markov initial) standard normals of _first_draws (or None)."""
    n = len(y)
    coupling = np.diag(scale) + np.asarray(misalignment)
    out = y + y @ coupling.T if coupling.any() else y.copy()
    out += np.asarray(bias)
    _, rng_white, rng_markov, rng_walk = streams
    z_turn_on, z_markov = first
    if np.any(turn_on):
        out += np.asarray(turn_on) * z_turn_on
    if np.any(white):
        out += rng_white.standard_normal((n, 3)) * (np.asarray(white) / math.sqrt(dt_s))
    if np.any(markov_sigma):
        state0 = np.asarray(markov_sigma) * z_markov
        _add_markov_means(
            rng_markov.standard_normal((n, 3, 2)),
            state0,
            *markov_coefficients(markov_sigma, markov_time_s, dt_s),
            out,
        )
    if np.any(walk):
        _add_markov_means(
            rng_walk.standard_normal((n, 3, 2)), np.zeros(3), *walk_coefficients(walk, dt_s), out
        )
    return quantise(out, intervals_s, quantum)


def corrupt_log(log, errors, seed, where="IMU log"):
    """Put sensor errors into an ideal log (the model of this module's docstring).

    Parameters
    ----------
    log : files.imu_log.ImuLog
        The ideal log: omega_dps (n, 3) in deg/s, f_mps2 (n, 3) in m/s^2, instrument axes.
    errors : SensorErrors
        The settings of every term, in the data sheets' units of their names.
    seed : int, tuple of ints or numpy.random.SeedSequence
        The seed of numpy.random.SeedSequence (seed_sequence); the draws follow STREAMS. An
        int gives the bytes it always gave.
    where : str or Path
        What InputError names for a bad seed or a log too short.

    Returns
    -------
    files.imu_log.ImuLog
        The same times with the errors in; the same inputs and seed give the same values.
    """
    if len(log) < 2:
        raise InputError(where, "sensor errors need a log of at least two samples")
    streams = streams_of(seed, where)
    dt_s = float(log.t_s[-1] - log.t_s[0]) / (len(log) - 1)
    intervals_s = np.append(np.diff(log.t_s), dt_s)
    e = errors
    first = _first_draws(e, streams)
    a = np.asarray
    omega_dps = _triad(
        np.asarray(log.omega_dps, dtype=float),
        dt_s,
        intervals_s,
        a(e.gyro_bias_dph) / HOUR_S,
        a(e.gyro_turn_on_bias_dph) / HOUR_S,
        a(e.gyro_scale_factor_ppm) * PPM,
        e.gyro_misalignment_rad,
        a(e.gyro_arw_dprh) / SQRT_HOUR_S,
        a(e.gyro_bias_instability_dph) / HOUR_S,
        e.gyro_bias_time_s,
        a(e.gyro_rrw_dphrh) / (HOUR_S * SQRT_HOUR_S),
        a(e.gyro_quantum_rad) / DEG_RAD,
        streams[0:4],
        (first.get("gyro turn-on"), first.get("gyro markov")),
    )
    f_mps2 = _triad(
        np.asarray(log.f_mps2, dtype=float),
        dt_s,
        intervals_s,
        a(e.accel_bias_mps2),
        a(e.accel_turn_on_bias_mps2),
        a(e.accel_scale_factor_ppm) * PPM,
        e.accel_misalignment_rad,
        a(e.accel_vrw_mpsrh) / SQRT_HOUR_S,
        a(e.accel_bias_instability_mps2),
        e.accel_bias_time_s,
        a(e.accel_rrw_mps2rh) / SQRT_HOUR_S,
        a(e.accel_quantum_mps),
        streams[4:8],
        (first.get("accel turn-on"), first.get("accel markov")),
    )
    return ImuLog(t_s=np.asarray(log.t_s, dtype=float).copy(), omega_dps=omega_dps, f_mps2=f_mps2)
