"""Where navigation starts: the start point a run gives (StartPoint, with the limits of its
coordinates and of the alignment interval), and the state at the first navigation sample when
navigation starts from the truth (``init`` truth) instead of the manual's alignment of the
aircraft at rest (section 3.2), so that the integration's own errors show apart from it."""

from dataclasses import dataclass

import numpy as np

from ins_sim.exceptions import named
from ins_sim.files import checks
from ins_sim.files.tables import rows_at
from ins_sim.nav.attitude import attitude_matrix

DEFAULT_ALIGN_S = 180.0
"""The manual's alignment: three minutes or more (section 4.1)."""
ALIGN_LIMITS_S = (1.0, 8.64e6)
"""An alignment interval holds at least a second of samples (the stationarity check judges
one-second windows) and at most 100 days."""
START_LIMITS = {
    "lat_deg": ("deg", -89.9, 89.9, " (the geographic frame fails at the poles)"),
    "lon_deg": ("deg", -180.0, 360.0, ""),
    "alt_m": (
        "m",
        -1000.0,
        100_000.0,
        " above the ellipsoid (below the Dead Sea to the edge of space)",
    ),
}
"""Unit and range of each coordinate of a start point, with the reason of the range."""


@dataclass(frozen=True)
class StartPoint:
    """Start of navigation: geodetic latitude and longitude (deg), ellipsoidal height (m)."""

    lat_deg: float
    lon_deg: float
    alt_m: float


def check_start(start, where):
    """InputError naming ``where`` unless each coordinate of the StartPoint ``start`` is within
    START_LIMITS."""
    for key, (unit, low, high, why) in START_LIMITS.items():
        checks.number(getattr(start, key), where, f"start {key}", unit, low, high, why)


@dataclass(frozen=True)
class StartState:
    """The state navigation starts from: attitude L (geographic to instrument axes), geodetic
    latitude and longitude (rad), ellipsoidal height (m), velocity East, North, Up (m/s)."""

    L: np.ndarray
    lat_rad: float
    lon_rad: float
    alt_m: float
    v_enu_mps: np.ndarray


def truth_start(truth, t_s, where):
    """The StartState of the truth row at time t_s.

    Parameters
    ----------
    truth : DataFrame
        A truth table of files.tables.NAV_COLUMNS (truth.csv).
    t_s : float
        The first navigation sample's time, s; matched to 0.1 ms.
    where : str or Path
        What InputError names when the row is missing (the truth file).

    Returns
    -------
    StartState
        Position, velocity and the attitude matrix of eq. 2.2 from the row's angles.
    """
    row = truth.iloc[
        rows_at(
            truth,
            [t_s],
            where,
            "truth",
            f"{named('init')} truth starts from the truth at the first navigation sample",
        )[0]
    ]
    angles_rad = np.radians([row["psi_deg"], row["theta_deg"], row["gamma_deg"]])
    return StartState(
        L=attitude_matrix(*angles_rad),
        lat_rad=float(np.radians(row["lat_deg"])),
        lon_rad=float(np.radians(row["lon_deg"])),
        alt_m=float(row["alt_m"]),
        v_enu_mps=row[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy(dtype=float),
    )
