"""What the report says in words: a "what you see" paragraph for each panel, and the note on
a free vertical channel that diverges, with its cause.

The free channel (the manual's; task 4.3, dynamic equations 1) obeys dh'' = omega_v^2 dh + b
with omega_v^2 = 2 g_e / a (nav.vertical): a constant vertical acceleration error b (an
accelerometer bias, or gravity computed unlike the flight's) gives
dh(t) = b / omega_v^2 (cosh(omega_v t) - 1), time constant 1/omega_v = 571 s. The note inverts
that law at the last sample: b = dh(T) omega_v^2 / (cosh(omega_v T) - 1), the constant error
that alone would give the height error seen.
"""

import textwrap

import numpy as np

from ins_sim.exceptions import named
from ins_sim.files.runs import increments_in
from ins_sim.nav.vertical import VERTICAL_RATE_RADPS, free_error_m
from ins_sim.report import text

DIVERGING_M = 10.0
"""A free vertical channel is said to diverge when its error at the end reaches this, m."""
NOTE_CHARS = 92
"""Characters per line of the note in its panel."""
MGAL_MPS2 = 1e-5
"""One milligal, m/s^2."""
GRAVITY_GAP = {
    "manual": "the manual's gravity (eq. 2.1) is 12-23 mGal weaker than JSBSim's "
    "(docs/studies/vertical.md)",
    "somigliana": "the Somigliana gravity is not JSBSim's model",
}
"""Why a gravity model misses the gravity of a JSBSim flight, by the model's label."""


def ideal_cause():
    """Why the free channel of an ideal log diverges."""
    return (
        "no sensor error, the log is ideal: the navigator's own errors (the alignment's tilt, "
        f"the method's integration error; {named('method')} precise {named('init')} truth "
        "shows the floor)"
    )


def is_ideal_log(settings, navigation):
    """True when the log navigated is a run's own imu.txt made with exact increments (a flight
    or a stationary run: run.json ``imu.increments``), which carries no sensor error."""
    return increments_in(settings) == "exact" and navigation.get("imu") == "imu.txt"


def equivalent_bias_mps2(up_m, nav_time_s):
    """The constant vertical acceleration error b (m/s^2) that gives a free channel the height
    error ``up_m`` at ``nav_time_s`` (the inverse of nav.vertical.free_error_m)."""
    return up_m / free_error_m(1.0, nav_time_s)


def vertical_note(err, settings, navigation):
    """The note on a free vertical channel whose error at the end reaches DIVERGING_M: the
    law, the equivalent acceleration error and its likely causes; None otherwise."""
    if navigation.get("vertical", "free") != "free" or len(err) < 2:
        return None
    up_m = float(err["up_m"].iloc[-1])
    end_s = float(err["nav_time_s"].iloc[-1])
    if not np.isfinite(up_m) or abs(up_m) < DIVERGING_M or end_s <= 0.0:
        return None
    b = equivalent_bias_mps2(up_m, end_s)
    causes = [
        ideal_cause() if is_ideal_log(settings, navigation) else "a vertical accelerometer bias"
    ]
    gravity = navigation.get("gravity")
    flown_in_jsbsim = "jsbsim" in ((settings or {}).get("versions") or {})
    if flown_in_jsbsim and gravity in GRAVITY_GAP:
        causes.insert(0, GRAVITY_GAP[gravity])
    cures = [f"{named('vertical')} baro2 or baro3 (an altimeter)"]
    if flown_in_jsbsim and gravity != "jsbsim":
        cures.append(f"{named('gravity')} jsbsim")
    tau_s = 1.0 / VERTICAL_RATE_RADPS
    paragraph = (
        "The free vertical channel diverges (the manual's task 4.3): dh'' = dh/tau^2 + b, "
        f"tau = sqrt(a/2g_e) = {tau_s:.0f} s, so dh = b tau^2 (cosh(t/tau) - 1). The end error "
        f"{_length(up_m)} is that of b = {b:+.3g} m/s^2 = {b / MGAL_MPS2:+.3g} mGal. Causes: "
        + "; ".join(causes)
        + ". Cure: "
        + " or ".join(cures)
        + "."
    )
    return "\n".join(textwrap.wrap(paragraph, NOTE_CHARS))


def note_lines(settings, navigation, scored):
    """The vertical note as lines for ``navigate`` to print (run.json ``settings``, the
    navigator's ``navigation`` settings, nav_errors.Scored ``scored``); [] without one."""
    note = vertical_note(scored.errors, settings, navigation)
    return note.split("\n") if note else []


def _length(x_m):
    """A length in m, in km from 999.5 m on (3 significant digits of m would print 1e+03)."""
    return f"{x_m / 1000.0:+.4g} km" if abs(x_m) >= 999.5 else f"{x_m:+.3g} m"


def _at_end(summary, column):
    return summary["errors"][column]["end"]


def _shown(value):
    """A figure of a caption: whole units from 1000 on, else 3 significant digits."""
    if value is None:
        return "undefined"
    return f"{value:.0f}" if abs(value) >= 1000.0 else f"{value:.3g}"


def _largest(errors, *columns):
    values = [errors[c]["max_abs"] for c in columns if errors[c]["max_abs"] is not None]
    return max(values) if values else None


def panel_captions(summary, facts, note=None):
    """{panel: paragraph} of what each panel of panels.overview_figure shows; ``facts`` is the
    Overview's (magnification, units, altitude_clipped); ``note`` the vertical note."""
    units = facts["units"]
    k = facts["magnification"]
    h_end = _shown(_at_end(summary, "horizontal_m"))
    errors = summary["errors"]
    track = (
        "The flight seen from above, in km East and North of the start (circle); the triangle "
        "is the lift-off, the square the true end, the cross the navigated end. "
    )
    track += (
        "The dashed navigated track is drawn as navigated: its error is large at this scale."
        if k == 1
        else f"The dashed navigated track is truth plus the horizontal error magnified ×{k:g}: "
        f"at true scale its {h_end} m at the end could not be told from the truth."
    )
    altitude = (
        "Height above the WGS-84 ellipsoid, truth (solid) and navigation (dashed). Coloured "
        "bands are the flight's phases, numbered as in the table of phases; the dotted line is "
        "the lift-off."
    )
    if facts["altitude_clipped"]:
        altitude += " The navigated height leaves the axes: the vertical error panel shows it."
    vertical = (
        f"Navigated minus true height, in {units['vertical']}; "
        f"{_shown(_at_end(summary, 'up_m'))} m at the end."
    )
    vertical += (
        " " + note.replace("\n", " ")
        if note
        else " The free channel (the manual's) is unstable, with a time constant of 571 s; "
        "the baro modes tie it to an altimeter."
    )
    return {
        "track": track,
        "altitude": altitude,
        "horizontal": (
            f"North and East position errors and their length, in {units['horizontal']}. The "
            f"horizontal error is {h_end} m at the end and "
            f"{_shown(errors['horizontal_m']['max_abs'])} m at most; "
            f"{text.drift_line(summary)}."
        ),
        "vertical": vertical,
        "velocity": (
            f"East and North velocity errors, in {units['velocity']}; the largest is "
            f"{_shown(_largest(errors, 'v_east_mps', 'v_north_mps'))} m/s. Horizontal "
            "position errors are their integral."
        ),
        "vertical_velocity": (
            f"Vertical velocity error, in {units['vertical_velocity']}; "
            f"{_shown(_at_end(summary, 'v_up_mps'))} m/s at the end."
        ),
        "attitude": (
            "Errors of the manual's angles, in "
            f"{units['attitude']}: heading psi (counted toward West), pitch theta and roll "
            f"gamma. Largest: heading {_shown(errors['psi_arcmin']['max_abs'])}, pitch "
            f"{_shown(errors['theta_arcmin']['max_abs'])}, roll "
            f"{_shown(errors['gamma_arcmin']['max_abs'])} arcmin."
        ),
    }
