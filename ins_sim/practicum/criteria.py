"""The grading criteria: a YAML file a teacher may replace (the default is ``criteria.yaml``
beside this module; docs/practicum.md derives its numbers).

Each criterion is a top-level key. ``coverage`` takes ``max_gap_s``; every other takes
``factor`` and a margin in its unit (``margin_m``, ``margin_mps`` or ``margin_arcmin``) and is
passed when its value is at most ``factor x base + margin``. A criterion left out of the file
is not graded; a key the file misspells is refused. The file is read by
files.yaml_keys.load_mapping, which refuses aliases and keys given twice.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ins_sim.constants import MAX_FLIGHT_S
from ins_sim.exceptions import InputError
from ins_sim.files.yaml_keys import load_mapping

DEFAULT_PATH = Path(__file__).resolve().parent / "criteria.yaml"
CRITERIA = {
    "coverage": ("s", "longest stretch of the navigation interval without a row"),
    "horizontal_end": ("m", "horizontal position error against the flight at the last row"),
    "vertical_end": ("m", "height error (magnitude) against the flight at the last row"),
    "horizontal_from_reference": (
        "m",
        "horizontal distance from the nearest reference solution at the last row",
    ),
    "vertical_from_reference": (
        "m",
        "height difference (magnitude) from the nearest reference solution at the last row",
    ),
    "velocity_from_reference": (
        "m/s",
        "|V - V_reference| of the nearest reference solution at the last row (10 columns)",
    ),
    "attitude_from_reference": (
        "arcmin",
        "largest of the psi, theta, gamma differences from the nearest reference solution at "
        "the last row (10 columns)",
    ),
}
"""name -> (unit, what its value is), in the order of the grade's table."""
MAX_FACTOR = 1000.0
"""Largest factor: a thousand times the reference's error passes any navigator that runs."""
MAX_MARGIN = 1e9
"""Largest margin in its unit (m, m/s or arcmin): beyond any error a flight can have, and far
from the floats' end, so that factor x base + margin stays finite."""
MARGIN_KEYS = {"m": "margin_m", "m/s": "margin_mps", "arcmin": "margin_arcmin"}
TEN_COLUMNS = ("velocity_from_reference", "attitude_from_reference")
"""Criteria of the velocity and attitude columns, graded for files of 10 columns only."""


@dataclass(frozen=True)
class Criterion:
    """One criterion: passed when value <= factor * base + margin (coverage: base 0, factor 0,
    margin = max_gap_s)."""

    name: str
    factor: float
    margin: float

    @property
    def unit(self):
        return CRITERIA[self.name][0]

    @property
    def what(self):
        return CRITERIA[self.name][1]

    def judge(self, value, base=0.0):
        """The grade's entry of this criterion for ``value`` (None if not finite) and ``base``."""
        bound = self.factor * base + self.margin
        finite = value is not None and bool(np.isfinite(value))
        return {
            "name": self.name,
            "what": self.what,
            "value": float(value) if finite else None,
            "bound": float(bound),
            "unit": self.unit,
            "pass": bool(finite and value <= bound),
            "factor": self.factor,
            "base": float(base),
            "margin": self.margin,
        }


@dataclass(frozen=True)
class Criteria:
    """The criteria of a file, in the order of CRITERIA; ``source`` names the file."""

    items: tuple
    source: str

    def applicable(self, columns):
        """The criteria that grade a file of ``columns`` columns."""
        return tuple(c for c in self.items if columns == 10 or c.name not in TEN_COLUMNS)


def load_criteria(path=None):
    """The criteria of a YAML file (default: DEFAULT_PATH).

    Parameters
    ----------
    path : str, Path or None

    Returns
    -------
    Criteria

    Raises
    ------
    InputError
        Naming the file and the key: not YAML, an alias, a key twice, an unknown criterion or
        key, a number that is negative or not finite, no criterion at all.
    """
    path = DEFAULT_PATH if path is None else Path(path)
    top = load_mapping(path)
    for name in top.data:
        if name not in CRITERIA:
            raise InputError(
                path, f"unknown criterion {name!r}; the criteria are {', '.join(CRITERIA)}"
            )
    items = []
    for name, (unit, _) in CRITERIA.items():
        if name not in top.data:
            continue
        section = top.section(name)
        if name == "coverage":
            gap_s = section.number("max_gap_s", "s", low=0.0, high=MAX_FLIGHT_S)
            items.append(Criterion(name, 0.0, gap_s))
        else:
            factor = section.number("factor", "(a pure number)", low=0.0, high=MAX_FACTOR)
            margin = section.number(MARGIN_KEYS[unit], unit, low=0.0, high=MAX_MARGIN)
            items.append(Criterion(name, factor, margin))
        section.done()
    if not items:
        raise InputError(path, f"no criterion; give one or more of {', '.join(CRITERIA)}")
    return Criteria(tuple(items), "default" if path == DEFAULT_PATH else str(path))
