"""The Allan deviation of a corrupted log (the ``allan`` command, app.allan): its six channels
are the sensor errors alone, imu-NAME.txt minus the ideal imu.txt of the same run (gyros in
deg/h, accelerometers in m/s^2), over the stationary part at the log's start: the 1 s windows
whose mean rate and specific force stay within nav.alignment's motion bounds of the first
window's. At rest the ideal log is constant, so the difference has the Allan deviation of the
corrupted log itself; in motion, scale factor and misalignment would add the motion's own
curve. Each channel's curve is fitted (analysis.allan_fit) and set beside the curve its
sensor-error settings predict.
"""

from dataclasses import dataclass

import numpy as np

from ins_sim.analysis import allan_fit
from ins_sim.constants import DEG_RAD, HOUR_S, SQRT_HOUR_S
from ins_sim.nav.alignment import MAX_FORCE_SPREAD_MPS2, MAX_RATE_SPREAD_DPS, WINDOW_S

CHANNELS = ("gyro z1", "gyro z2", "gyro z3", "accel z1", "accel z2", "accel z3")
MIN_STATIONARY_S = 60.0
"""The stationary part must last this long for a curve worth drawing."""
CSV_DECIMALS = 12
"""Digits after the point of allan.csv's deviations: accelerometers' reach 1e-6 m/s^2."""
FILES = ("allan.csv", "allan.json", "allan.png", "allan.html")
KIND = "ins_sim allan"


def stationary_samples(log, rate_hz):
    """Samples at the start of an ideal log before its first 1 s window whose mean rate or
    specific force departs from the first window's by more than the alignment's bounds."""
    per = max(1, int(round(WINDOW_S * rate_hz)))
    windows = len(log) // per
    w = log.omega_dps[: windows * per].reshape(windows, per, 3).mean(axis=1)
    f = log.f_mps2[: windows * per].reshape(windows, per, 3).mean(axis=1)
    moving = (np.linalg.norm(w - w[0], axis=1) > MAX_RATE_SPREAD_DPS) | (
        np.linalg.norm(f - f[0], axis=1) > MAX_FORCE_SPREAD_MPS2
    )
    return (int(np.argmax(moving)) if moving.any() else windows) * per


def preset_terms(errors):
    """{channel: Fit} of the settings in the channels' units (deg/h, m/s^2): for the gyros
    N = ARW x 60 (1 deg/sqrt(h) = 60 deg/h sqrt(s)), for the accelerometers N = VRW / 60
    (1 m/s/sqrt(h) = 1/60 m/s/sqrt(s)), K = RRW / 60 for both, q in units times s."""
    out = {}
    for k, channel in enumerate(CHANNELS):
        axis = k % 3
        if channel.startswith("gyro"):
            q = errors.gyro_quantum_rad[axis] / DEG_RAD * HOUR_S
            white = errors.gyro_arw_dprh[axis] * SQRT_HOUR_S
            sigma, time_s = errors.gyro_bias_instability_dph[axis], errors.gyro_bias_time_s[axis]
            walk = errors.gyro_rrw_dphrh[axis] / SQRT_HOUR_S
        else:
            q = errors.accel_quantum_mps[axis]
            white = errors.accel_vrw_mpsrh[axis] / SQRT_HOUR_S
            sigma, time_s = errors.accel_bias_instability_mps2[axis], errors.accel_bias_time_s[axis]
            walk = errors.accel_rrw_mps2rh[axis] / SQRT_HOUR_S
        out[channel] = allan_fit.Fit(q, white, sigma, time_s if sigma > 0.0 else None, walk)
    return out


def in_sheet_units(channel, fit):
    """A Fit as the data sheets' numbers (preset_terms inverted): ARW in deg/sqrt(h) or VRW
    in m/s/sqrt(h), bias instability, its time, RRW per sqrt(h), quantum (rad or m/s)."""
    gyro = channel.startswith("gyro")
    return {
        "white": fit.white / SQRT_HOUR_S if gyro else fit.white * SQRT_HOUR_S,
        "markov_sigma": fit.markov_sigma,
        "markov_time_s": fit.markov_time_s,
        "walk": fit.walk * SQRT_HOUR_S,
        "quantum": fit.quantum * DEG_RAD / HOUR_S if gyro else fit.quantum,
    }


UNITS = {
    "gyro": {
        "white": "deg/sqrt(h)",
        "markov_sigma": "deg/h",
        "walk": "deg/h/sqrt(h)",
        "quantum": "rad",
    },
    "accel": {
        "white": "m/s/sqrt(h)",
        "markov_sigma": "m/s^2",
        "walk": "m/s^2/sqrt(h)",
        "quantum": "m/s",
    },
}


def term_unit(channel, term):
    """The unit of a term of TERM_NAMES of a channel of CHANNELS (the data sheets')."""
    return UNITS[channel.split()[0]].get(term, "s")


TERM_NAMES = ("white", "markov_sigma", "markov_time_s", "walk", "quantum")
"""The fitted terms of each channel, in the data sheets' units (in_sheet_units)."""
FIT_TERM = {
    "white": "white",
    "markov_sigma": "markov",
    "markov_time_s": "markov",
    "walk": "walk",
    "quantum": "quantum",
}
"""The allan_fit.TERMS entry each of TERM_NAMES belongs to."""
NOT_DETECTED = "not detected"
"""How a fitted term the data do not support is shown (allan_fit.DETECTION_SE); None in the
rows and null in allan.json."""


@dataclass(frozen=True)
class LogFit:
    """The Allan analysis of a log: the measured curve (allan_fit.measure), the fitted and the
    settings' terms of each channel (rows: {channel, TERM_fitted, TERM_settings}; TERM_fitted
    None for a term not detected), the settings' model curve of each channel, the settings as
    Fits, and the stationary samples used."""

    curve: object
    rows: list
    models: dict
    presets: dict
    samples: int


def fit_log(ideal, corrupted, errors, rate_hz):
    """LogFit of the corrupted ImuLog against the ideal one (same sample times) over the
    first ``samples`` at rest (stationary_samples of the ideal log), with the SensorErrors
    ``errors`` that made it; the caller checks that the rest lasts MIN_STATIONARY_S."""
    n = stationary_samples(ideal, rate_hz)
    dt_s = 1.0 / rate_hz
    y = np.column_stack(
        [
            (corrupted.omega_dps[:n] - ideal.omega_dps[:n]) * HOUR_S,
            corrupted.f_mps2[:n] - ideal.f_mps2[:n],
        ]
    )
    curve = allan_fit.measure(y, dt_s)
    presets = preset_terms(errors)
    rows, models = [], {}
    for k, channel in enumerate(CHANNELS):
        fitted = allan_fit.fit(curve, k, dt_s, n * dt_s)
        preset = presets[channel]
        models[channel] = allan_fit.model_deviation(
            preset.coefficients, preset.markov_time_s, curve.tau_s
        )
        row = {"channel": channel}
        got, want = in_sheet_units(channel, fitted), in_sheet_units(channel, preset)
        for term in TERM_NAMES:
            row[f"{term}_fitted"] = got[term] if fitted.detected[FIT_TERM[term]] else None
            row[f"{term}_settings"] = want[term]
        rows.append(row)
    return LogFit(curve, rows, models, presets, n)
