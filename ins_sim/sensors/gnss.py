"""The settings of a simulated GNSS receiver (flight.gnss makes its fixes from a flight's
truth): the fix rate, the latency of the time tags, white and first-order Gauss-Markov
position errors, white velocity errors, outages, outliers, and the antenna's lever arm.

Defaults: a single-frequency code receiver. Horizontal white error 2.1 m per axis: the
2.5 m CEP of the u-blox NEO-M8 data sheet (UBX-13003366, "Horizontal position accuracy",
GPS & GLONASS) over the CEP of a circular Gaussian, 1.1774 sigma. Vertical 3.6 m: 1.7 times
the horizontal, the usual VDOP/HDOP ratio of an open-sky constellation (Kaplan and Hegarty,
*Understanding GPS/GNSS*, 3rd ed., section 11.2). Velocity 0.05 m/s per axis (the same data
sheet's velocity accuracy). No Gauss-Markov error, outage or outlier unless asked.
"""

import math
from dataclasses import dataclass, fields

import numpy as np

from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import checks

MAX_RATE_HZ = 100.0
"""Fixes at most at the log's rate (the practicum's 100 Hz)."""
MAX_LATENCY_S = 10.0
MAX_SIGMA_M = 1e4
MAX_VEL_SIGMA_MPS = 100.0
MAX_LEVER_ARM_M = 100.0
"""An antenna is on the aircraft: at most 100 m from the IMU along each axis."""
MAX_TAU_S = 1e6
MAX_OUTAGE_S = 1e7


@dataclass(frozen=True)
class GnssSettings:
    """A GNSS receiver and its antenna.

    rate_hz: fixes per second; latency_s: a fix time-tagged t_s describes the antenna at
    t_s - latency_s; sigma_m: white position error (horizontal per axis, vertical), m;
    vel_sigma_mps: white velocity error per axis, m/s; markov_sigma_m, markov_tau_s: a
    first-order Gauss-Markov position error per axis (steady sigma horizontal and vertical, m;
    correlation time, s); outages: (start_s, duration_s) windows without fixes, times from the
    log's first sample; outlier_rate, outlier_m: the chance that a fix is an outlier, and its
    displacement (m, along a random direction); lever_arm_m: the antenna from the IMU in
    instrument axes (right wing, nose, up), m.
    """

    rate_hz: float = 1.0
    latency_s: float = 0.0
    sigma_m: tuple = (2.1, 3.6)
    vel_sigma_mps: float = 0.05
    markov_sigma_m: tuple = (0.0, 0.0)
    markov_tau_s: float = 0.0
    outages: tuple = ()
    outlier_rate: float = 0.0
    outlier_m: float = 0.0
    lever_arm_m: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        set_ = object.__setattr__

        def number(key, unit, low, high):
            set_(
                self, key, checks.number(getattr(self, key), Parameter(key), None, unit, low, high)
            )

        def pair(key, high):
            value = checks.vector(
                getattr(self, key), Parameter(key), key, "m", size=2, axes="horizontal, vertical"
            )
            for x in value:
                checks.number(x, Parameter(key), None, "m", 0.0, high)
            set_(self, key, value)

        number("rate_hz", "Hz", 0.0, MAX_RATE_HZ)
        if not self.rate_hz > 0.0:
            raise InputError(Parameter("rate_hz"), "expected a positive rate in Hz, found 0")
        number("latency_s", "s", 0.0, MAX_LATENCY_S)
        pair("sigma_m", MAX_SIGMA_M)
        number("vel_sigma_mps", "m/s", 0.0, MAX_VEL_SIGMA_MPS)
        pair("markov_sigma_m", MAX_SIGMA_M)
        number("markov_tau_s", "s", 0.0, MAX_TAU_S)
        if any(self.markov_sigma_m) and not self.markov_tau_s > 0.0:
            raise InputError(
                Parameter("markov_tau_s"),
                "a Gauss-Markov error needs a positive correlation time, s",
            )
        set_(self, "outages", tuple(_outage(o) for o in self.outages))
        number("outlier_rate", "probability", 0.0, 1.0)
        number("outlier_m", "m", 0.0, MAX_SIGMA_M)
        arm = checks.vector(self.lever_arm_m, Parameter("lever_arm_m"), "lever_arm_m", "m")
        for x in arm:
            checks.number(x, Parameter("lever_arm_m"), None, "m", -MAX_LEVER_ARM_M, MAX_LEVER_ARM_M)
        set_(self, "lever_arm_m", arm)

    def mapping(self):
        """The settings as JSON-ready values (lists), read back by settings_from_mapping."""
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = (
                [list(o) for o in value]
                if f.name == "outages"
                else (list(value) if isinstance(value, tuple) else value)
            )
        return out

    def in_outage(self, since_start_s):
        """True where the times ``since_start_s`` (s from the log's first sample, an array)
        fall in an outage window [start, start + duration)."""
        t = np.asarray(since_start_s, dtype=float)
        out = np.zeros(t.shape, dtype=bool)
        for start_s, duration_s in self.outages:
            out |= (t >= start_s) & (t < start_s + duration_s)
        return out


def _outage(value):
    """(start_s, duration_s) of an outage, checked."""
    where = Parameter("outages")
    pair = checks.vector(value, where, "outage", "s", size=2, axes="start_s, duration_s")
    start_s = checks.number(pair[0], where, "outage start", "s", 0.0, MAX_OUTAGE_S)
    duration_s = checks.number(pair[1], where, "outage duration", "s", 0.0, MAX_OUTAGE_S)
    if not duration_s > 0.0:
        raise InputError(where, "an outage lasts a positive time, s")
    return (start_s, duration_s)


def settings_from_mapping(mapping, where, label=None, whole="GNSS settings"):
    """GnssSettings from a mapping (a scenario's ``gnss.NAME``, run.json, the command line's
    values): keys are the fields of GnssSettings; InputError naming ``where`` and the key
    (``label(key)``, default "key KEY") for an unknown key or a bad value, or the mapping
    (``whole``) when it is none."""
    if not isinstance(mapping, dict):
        raise InputError(
            where,
            f"{whole} should be a mapping of the receiver's settings, found "
            f"{checks.shown(mapping)}",
        )
    label = label or (lambda key: f"key {key}")
    known = {f.name for f in fields(GnssSettings)}
    for key in mapping:
        if key not in known:
            raise InputError(
                where,
                f"{label(key)}: unknown GNSS setting; expected one of {', '.join(sorted(known))}",
            )
    values = {}
    for key, value in mapping.items():
        if isinstance(value, list):
            value = tuple(tuple(v) if isinstance(v, list) else v for v in value)
        values[key] = value
    try:
        return GnssSettings(**values)
    except InputError as exc:
        key = exc.parameter
        raise InputError(
            where, f"{label(key) if key else 'GNSS settings'}: {exc.problem}"
        ) from None


def record(settings, seed, file_name):
    """The run.json entry of a GNSS file made by the simulation (run.json: gnss.NAME)."""
    return {"file": file_name, "seed": int(seed), "settings": settings.mapping()}


def markov_step(sigma, tau_s, dt_s):
    """(a, b) of the exact discretisation x_{k+1} = a x_k + b w_k, w_k ~ N(0, 1), of a
    first-order Gauss-Markov process of steady sigma and correlation time tau over dt (Gelb,
    *Applied Optimal Estimation*, 1974, table 3.8-1): a = exp(-dt/tau), b = sigma
    sqrt(1 - a^2)."""
    a = math.exp(-dt_s / tau_s)
    return a, sigma * math.sqrt(1.0 - a * a)
