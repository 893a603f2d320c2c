"""The checks every input shares, each written once: names, random seeds, finite numbers and
vectors, whatever they come from (a YAML key, a ``run.json`` key or a command-line flag).

Each check takes ``where`` (the file or flag the value came from) and ``label`` (how the
message names the value, e.g. ``key start.lat_deg`` or ``--gyro-bias-dph``) and raises
InputError with one line naming both and what was expected. A message never quotes more
than SHOWN_CHARS characters of a value.
"""

import math
import numbers
import re

from ins_sim.exceptions import InputError
from ins_sim.files import bounded

NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*")
MAX_NAME_CHARS = 64
"""Names of scenarios, sensor errors and results become file names (runs/NAME,
imu-NAME.txt, nav-NAME.csv): letters, digits, '.', '_' and '-', starting with a letter or
digit, short enough for any file system once prefixed."""
SHOWN_CHARS = 80
"""A value quoted in a message is cut to this many characters."""


def shown(value):
    """repr(value), cut to SHOWN_CHARS characters (a huge or deeply nested value is never
    printed whole)."""
    if isinstance(value, (list, tuple, dict)) and len(value) > SHOWN_CHARS:
        return f"a {type(value).__name__} of {len(value)} items"
    text = repr(value)
    return text if len(text) <= SHOWN_CHARS else text[: SHOWN_CHARS - 3] + "..."


def check_name(name, where, what="name"):
    """``name`` if it is a valid NAME of at most MAX_NAME_CHARS characters; else InputError."""
    if not isinstance(name, str) or len(name) > MAX_NAME_CHARS or not NAME.fullmatch(name):
        raise InputError(
            where,
            f"{what} {shown(name)} may hold only letters, digits, '.', '_' and '-', starting "
            "with a "
            f"letter or digit, at most {MAX_NAME_CHARS} characters",
        )
    return name


MAX_SEED_DIGITS = 20
"""Digits of the largest seed: 2**64 - 1 has 20; a seed of thousands of digits is no seed
anyone means (and Python refuses to read integers past 4300 digits)."""


def check_seed(seed, where, label=None):
    """``seed`` as an int if it is a non-negative integer (Python's or numpy's; the entropy of
    numpy.random.SeedSequence); else InputError naming ``where`` and ``label`` (if given)."""
    prefix = f"{label}: " if label else ""
    if isinstance(seed, str) and seed.isascii() and seed.isdigit():  # a flag's text, too long
        raise InputError(
            where,
            f"{prefix}expected a non-negative integer of at most {MAX_SEED_DIGITS} digits, "
            f"found {len(seed)} digits",
        )
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise InputError(where, f"{prefix}expected a non-negative integer, found {shown(seed)}")
    if seed >= 10**MAX_SEED_DIGITS:
        raise InputError(
            where,
            f"{prefix}expected a non-negative integer of at most {MAX_SEED_DIGITS} digits, "
            f"found {len(str(seed))} digits",
        )
    return int(seed)


def is_real(value):
    """True for an int or float that is not a bool."""
    return not isinstance(value, bool) and isinstance(value, (int, float))


def _as_float(value):
    """float(value), infinite for an integer beyond the floats."""
    try:
        return float(value)
    except OverflowError:
        return math.inf


def number(value, where, label, unit, low=-math.inf, high=math.inf, why=""):
    """``value`` as a float if it is a finite real number in [low, high]; ``unit`` names the
    unit in messages and ``why`` gives the reason of the range. ``label`` (None for a flag,
    which ``where`` names) prefixes the message."""
    prefix = f"{label}: " if label else ""
    if not is_real(value) or not math.isfinite(_as_float(value)):
        raise InputError(where, f"{prefix}expected a number in {unit}, found {shown(value)}")
    if not low <= value <= high:
        raise InputError(
            where, f"{prefix}{value:g} {unit} is outside [{low:g}, {high:g}] {unit}{why}"
        )
    return float(value)


def flag(value, name, unit, low=-math.inf, high=math.inf, why=""):
    """A numeric command-line flag's value checked as ``number`` (None passes: not given)."""
    return None if value is None else number(value, name, None, unit, low, high, why)


def vector(value, where, label, unit, size=3, axes="axes z1, z2, z3"):
    """``value`` as a tuple of ``size`` floats if it is a list of that many finite numbers."""
    if not isinstance(value, (list, tuple)) or len(value) != size:
        found = f"{len(value)} values" if isinstance(value, (list, tuple)) else shown(value)
        raise InputError(
            where, f"{label}: expected {size} numbers ({axes}) in {unit}, found {found}"
        )
    if not all(is_real(x) and math.isfinite(_as_float(x)) for x in value):
        raise InputError(where, f"{label}: expected finite numbers, found {shown(list(value))}")
    return tuple(float(x) for x in value)


def numbers_from_text(text, where):
    """The comma-separated numbers of a flag's value ("1,-2,3.5") as a list of floats: ASCII
    decimals as in a log (bounded.NUMBER; not "1_0" or non-ASCII digits, which float() would
    take), or nan/inf, which the caller's range check names."""
    fields = [x.strip(" \t") for x in text.split(",")]
    if not all(bounded.NUMBER.match(x) or bounded.NOT_FINITE.match(x) for x in fields):
        raise InputError(where, f"expected numbers separated by commas, found {shown(text)}")
    return [float(x) for x in fields]
