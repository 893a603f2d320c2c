"""``start.txt`` of a hand-out (docs/formats.md, "start.txt"): the start point and the alignment
a student navigates from, one ``key = value`` a line, each under a comment in Russian and
English; ``#`` starts a comment, blank lines are skipped.

    lat_deg      latitude phi0 of the start, deg (geodetic, WGS-84)
    lon_deg      longitude lambda0 of the start, deg
    alt_m        height h0 of the start above the WGS-84 ellipsoid, m
    align_s      alignment time, s: the first seconds of the log, the aircraft at rest
    nav_start_s  the first sample time of navigation (the end of the alignment), s
    rate_hz      the log's rate, Hz

Every key is required once; the numbers are ASCII decimals (bounded.NUMBER). ``navigate
HANDOUT/`` reads it where a run directory has run.json (as_settings).
"""

import math
from pathlib import Path

from ins_sim.exceptions import InputError
from ins_sim.files import checks
from ins_sim.files.bounded import NUMBER, read_settings_text
from ins_sim.files.intake import MAX_NUMBER_CHARS

START_NAME = "start.txt"
KEYS = {
    "lat_deg": ("широта φ0, ° / latitude phi0, deg (geodetic, WGS-84)", ".10f"),
    "lon_deg": ("долгота λ0, ° / longitude lambda0, deg", ".10f"),
    "alt_m": (
        "высота h0 над эллипсоидом WGS-84, м / height h0 above the WGS-84 ellipsoid, m",
        ".4f",
    ),
    "align_s": (
        "время выставки, с (первые с записи) / alignment time, s (the first seconds of the log)",
        "g",
    ),
    "nav_start_s": (
        "начало навигации (конец выставки), с / navigation starts (the alignment ends), s",
        ".4f",
    ),
    "rate_hz": ("частота записи, Гц / the log's rate, Hz", "g"),
}
"""Key -> (its comment, how it is written)."""
TITLE = "# Точка старта и начальная выставка / Start point and initial alignment\n"


def format_start(values):
    """The bytes of start.txt of ``values`` {key of KEYS: number}."""
    lines = [TITLE]
    for key, (comment, spec) in KEYS.items():
        lines.append(f"# {comment}\n{key} = {values[key]:{spec}}\n")
    return "".join(lines).encode("utf-8")


def read_start(path, limits=None):
    """{key of KEYS: float} of the start.txt ``path``; ``limits`` {key: (unit, low, high,
    why)} checks the ranges of those keys. InputError naming the file and line for a line
    that is not ``key = number``, an unknown or repeated key, a value out of its range; naming
    the file for a key missing."""
    path = Path(path)
    values, lines = {}, {}
    for number, raw in enumerate(read_settings_text(path).splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        where = f"{path}:{number}"
        key, sep, value = (part.strip() for part in line.partition("="))
        if not sep or key not in KEYS:
            raise InputError(
                where,
                f"expected 'key = number' with a key of {', '.join(KEYS)}, found "
                f"{checks.shown(line)}",
            )
        if key in values:
            raise InputError(where, f"key {key} given again (first on line {lines[key]})")
        if not NUMBER.match(value):
            raise InputError(where, f"key {key}: expected a number, found {checks.shown(value)}")
        values[key], lines[key] = float(value), number
        if len(value) > MAX_NUMBER_CHARS or not math.isfinite(values[key]):
            raise InputError(
                where,
                f"key {key}: {checks.shown(value)} is no finite number of at most "
                f"{MAX_NUMBER_CHARS} characters",
            )
        if limits and key in limits:
            checks.number(values[key], where, f"key {key}", *limits[key])
    missing = [key for key in KEYS if key not in values]
    if missing:
        raise InputError(
            path, f"missing key {', '.join(missing)} (a start.txt holds {', '.join(KEYS)})"
        )
    return values


def as_settings(values):
    """The run.json keys of a start.txt's ``values``: start, align_s and imu.rate_hz."""
    return {
        "start": {key: values[key] for key in ("lat_deg", "lon_deg", "alt_m")},
        "align_s": values["align_s"],
        "imu": {"rate_hz": values["rate_hz"]},
    }
