"""run.json read with its types checked (docs/formats.md), so that every reader of a run's
settings may rely on them: each key the package reads has the type it is read as (a number, a
whole number, a text, a mapping, a list, or null where the format allows it), and no text in
the file holds a control character (exceptions.is_control: a terminal's escape sequence, a
bidirectional override) that a report, a GPX file or a terminal would carry on. A wrong key
is one line naming it: ``run.json: key imu.rate_hz should be a number, found 'fast'``. Ranges
are checked where a value is used (the start point's limits by inputs.run, for instance).
Keys the package does not read are let through, their texts checked."""

from ins_sim.exceptions import InputError, is_control
from ins_sim.files import checks

NUMBER, INTEGER, TEXT = "a number", "a whole number", "a text"


class Optional:
    """``kind`` or null."""

    def __init__(self, kind):
        self.kind = kind


class EachOf:
    """A mapping of any keys whose values are all ``kind``."""

    def __init__(self, kind):
        self.kind = kind


SENSOR_ERRORS_ENTRY = {"imu": TEXT, "seed": INTEGER, "preset": Optional(TEXT), "errors": {}}
GNSS_ENTRY = {
    "file": TEXT,
    "seed": INTEGER,
    "settings": {
        "rate_hz": NUMBER,
        "latency_s": NUMBER,
        "sigma_m": [NUMBER],
        "vel_sigma_mps": NUMBER,
        "markov_sigma_m": [NUMBER],
        "markov_tau_s": NUMBER,
        "outages": [[NUMBER]],
        "outlier_rate": NUMBER,
        "outlier_m": NUMBER,
        "lever_arm_m": [NUMBER],
    },
}
"""gnss.NAME (sensors.gnss.record); the settings' ranges are checked where they are read."""
SCHEMA = {
    "scenario": TEXT,
    "scenario_file": TEXT,
    "aircraft": Optional({"name": TEXT, "jsbsim_model": TEXT}),
    "start": {"lat_deg": NUMBER, "lon_deg": NUMBER, "alt_m": NUMBER},
    "align_s": NUMBER,
    "settle_s": NUMBER,
    "duration_s": Optional(NUMBER),
    "imu": {"rate_hz": NUMBER, "lever_arm_m": [NUMBER], "increments": TEXT},
    "seed": Optional(INTEGER),
    "sensor_errors": Optional(EachOf(SENSOR_ERRORS_ENTRY)),
    "gnss": Optional(EachOf(GNSS_ENTRY)),
    "phases": [{"name": TEXT, "start_s": NUMBER, "kind": TEXT, "targets": EachOf(NUMBER)}],
    "liftoff": Optional({"t_s": NUMBER, "vc_mps": NUMBER}),
    "versions": EachOf(TEXT),
    "flight_id": TEXT,
    "pilot": TEXT,
    "end": {"reason": TEXT, "t_s": NUMBER, "problem": TEXT},
}
"""The keys the package reads and their kinds: a mapping of known keys (others let through), a
list of one kind, EachOf, Optional, or NUMBER, INTEGER, TEXT."""


def _fail(path, key, kind, value):
    expected = "a mapping of keys" if isinstance(kind, (dict, EachOf)) else kind
    expected = "a list" if isinstance(kind, list) else expected
    raise InputError(path, f"key {key} should be {expected}, found {checks.shown(value)}")


def _texts(path, key, value):
    """InputError if a text anywhere in ``value`` (keys included) holds a control character."""
    if isinstance(value, str):
        bad = next((c for c in value if is_control(c)), None)
        if bad is not None:
            raise InputError(path, f"key {key}: holds the control character {bad!r}")
    elif isinstance(value, dict):
        for k, v in value.items():
            _texts(path, f"{key}.{k}" if key else k, k)
            _texts(path, f"{key}.{k}" if key else k, v)
    elif isinstance(value, list):
        for k, v in enumerate(value):
            _texts(path, f"{key}[{k}]", v)


def _check(path, key, kind, value):
    if isinstance(kind, Optional):
        if value is not None:
            _check(path, key, kind.kind, value)
    elif kind == NUMBER:
        if not checks.is_real(value):
            _fail(path, key, kind, value)
    elif kind == INTEGER:
        if isinstance(value, bool) or not isinstance(value, int):
            _fail(path, key, kind, value)
    elif kind == TEXT:
        if not isinstance(value, str):
            _fail(path, key, kind, value)
    elif isinstance(kind, list):
        if not isinstance(value, list):
            _fail(path, key, kind, value)
        for k, item in enumerate(value):
            _check(path, f"{key}[{k}]", kind[0], item)
    elif isinstance(kind, EachOf):
        if not isinstance(value, dict):
            _fail(path, key, kind, value)
        for name, item in value.items():
            _check(path, f"{key}.{name}", kind.kind, item)
    elif not isinstance(value, dict):
        _fail(path, key, kind, value)
    else:
        for name, inner in kind.items():
            if name in value:
                _check(path, f"{key}.{name}" if key else name, inner, value[name])


def check_settings(settings, path):
    """``settings`` (run.json's object, read from ``path``) if every key of SCHEMA present has
    its kind and no text holds a control character; InputError naming the first key that
    does not."""
    _texts(path, "", settings)
    _check(path, "", SCHEMA, settings)
    return settings
