"""``stationary``: the ideal log of an aircraft at rest, from the formulas (flight.stationary),
written as a run directory."""

from ins_sim.app.outcome import Outcome
from ins_sim.constants import MAX_FLIGHT_S
from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import checks
from ins_sim.nav.start import ALIGN_LIMITS_S, START_LIMITS

ANGLE_LIMITS_DEG = {
    "psi_deg": (-180.0, 180.0),
    "theta_deg": (-90.0, 90.0),
    "gamma_deg": (-180.0, 180.0),
}
"""The ranges of the attitude angles of the aircraft at rest (conventions: psi toward West)."""


def run(out, *, lat_deg, lon_deg, alt_m, psi_deg, theta_deg, gamma_deg, duration_s, align_s):
    """Write the run directory ``out`` of an aircraft at rest at the point (deg, deg, m above
    the ellipsoid) with the attitude psi, theta, gamma (deg), ``duration_s`` long (s) with the
    alignment interval ``align_s`` (s) recorded; each value checked first."""
    from ins_sim.flight import stationary

    given = {"lat_deg": lat_deg, "lon_deg": lon_deg, "alt_m": alt_m}
    for key, (unit, low, high, why) in START_LIMITS.items():
        checks.number(given[key], Parameter(key), None, unit, low, high, why)
    angles = {"psi_deg": psi_deg, "theta_deg": theta_deg, "gamma_deg": gamma_deg}
    for key, (low, high) in ANGLE_LIMITS_DEG.items():
        checks.number(angles[key], Parameter(key), None, "deg", low, high)
    align_s = checks.number(align_s, Parameter("align_s"), None, "s", *ALIGN_LIMITS_S)
    duration_s = checks.number(duration_s, Parameter("duration_s"), None, "s", 1.0, MAX_FLIGHT_S)
    if duration_s <= align_s:
        raise InputError(
            Parameter("duration_s"),
            f"{duration_s:g} s is not longer than the alignment of {align_s:g} s",
        )
    log, written = stationary.write_stationary_run(
        out, lat_deg, lon_deg, alt_m, psi_deg, theta_deg, gamma_deg, duration_s, align_s
    )
    what = "wrote" if written else "kept (it already holds this very run)"
    line = f"{what} {out}: {len(log)} samples of a stationary aircraft at lat {lat_deg} deg"
    return Outcome([line], [out] if written else [])
