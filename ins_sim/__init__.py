"""ins_sim: the strapdown inertial navigation practicum of Moscow State University
("Determining a trajectory from inertial sensor readings", Vasineva, Kozlov, ed. Golovan),
flown by JSBSim and navigated by the manual's algorithm.

Conventions (one charter for the whole package; docs/conventions.md says it at length)
------------------------------------------------------------------------------------
Frames
    geographic (the manual's ``x``): x1 East, x2 North, x3 Up along the ellipsoid normal
    (WGS-84); instrument ``z``: z1 toward the right wing, z2 tail to nose, z3 up, normal to the
    wing plane. A level aircraft heading North has z = x. In names the geographic frame is
    spelled ``enu`` (``v_enu_mps``, ``gravity_enu_mps2``) or by its axes ``east``, ``north``,
    ``up`` (``v_east_mps``); the manual's subscript x stays in formulas only.
Attitude
    ``L`` maps geographic to instrument coordinates, l_z = L l_x (manual eq. 2.2); its rows
    are the instrument axes written in geographic axes. Euler sequence x -psi-> about x3,
    -theta-> about the new x1, -gamma-> about z2.
    psi, true heading, is counted from North **toward West**: psi = -(aviation heading),
    wrapped to (-180, 180]. A nose pointing East has psi = -90 deg.
    theta, pitch, nose up positive, [-90, 90]; gamma, roll, right wing down positive.
Skew matrix
    hat(w) = [[0, w3, -w2], [-w3, 0, w1], [w2, -w1, 0]] (eq. 3.4), so hat(w) v = v x w:
    the transpose of the usual cross-product matrix.
Units and names
    SI inside, degrees at the edges; every name that crosses a module boundary carries
    its unit: _s, _m, _mps, _mps2, _rad, _deg, _radps, _dps, _hz.
    Sensor-error settings (``sensor_errors``) add the data sheets' customary units:
    _dph deg/h, _dprh deg/sqrt(h), _dphrh deg/h/sqrt(h), _mpsrh m/s/sqrt(h),
    _mps2rh m/s^2/sqrt(h), _ppm parts per million; scores add _arcmin (attitude errors),
    _kmph and _kn (drift rates in km/h and nautical miles per hour).
Arrays
    (n, 3) with one row per sample; matrices (3, 3) or (n, 3, 3).
Time
    seconds of simulation time; IMU sample i holds the mean rate and mean specific force
    over [t_i, t_{i+1}] at 100 Hz.

Layout (imports go one way, bottom to top; tests/test_layout.py enforces it)
-----------------------------------------------------------------------------
    version, constants, exceptions,  the version; numbers with sources; InputError and how
    parameters, files                text names a parameter; the flags' spelling; files
    sensors                          sensor-error model, presets, the altimeter
    nav                              Earth, attitude, alignment, the start, NavigatorConfig,
                                     the navigators, vertical loops
    flight | scoring | analysis      JSBSim flights and their truth | errors against truth |
                                     the Allan deviation and the covariance model
    inputs | report | live           a run's input resolved and read with its checks | text,
                                     pages, plots, KML/GPX | FlightGear and the keyboard
    studies | practicum | montecarlo the manual's study tasks; hand-outs, grades, classes; the
                                     Monte Carlo's engine, realizations and statistics
    app                              one use case per command, returning an Outcome
    api                              the front door for notebooks
    cli                              the command line: a registry of command modules

``files`` is usable from every layer; modules of one layer do not import each other; only
``flight/jsbsim_fdm.py`` imports jsbsim.

This module imports nothing heavy: a navigator-only user never loads JSBSim. ``ins_sim.fly``,
``ins_sim.navigate`` and ``ins_sim.score`` are those of ``ins_sim.api``, loaded on first use.
"""

import os
import tempfile
from pathlib import Path

from ins_sim.version import __version__

__all__ = ["__version__", "fly", "navigate", "score"]


def _numba_cache_dir():
    """numba caches compiled code beside the sources; where the package folder is read-only
    (an installed wheel) the cache goes to the user's cache folder instead."""
    package = Path(__file__).resolve().parent
    if "NUMBA_CACHE_DIR" in os.environ or os.access(package, os.W_OK):
        return
    base = os.environ.get("XDG_CACHE_HOME") or (
        Path.home() / ".cache" if Path.home().is_dir() else tempfile.gettempdir()
    )
    os.environ["NUMBA_CACHE_DIR"] = str(Path(base) / "ins_sim" / "numba")


_numba_cache_dir()


def __getattr__(name):
    if name in ("fly", "navigate", "score"):
        from ins_sim import api

        return getattr(api, name)
    raise AttributeError(f"module 'ins_sim' has no attribute {name!r}")
