"""The picture of one navigation result against truth (``report.png``; the HTML page shows its
panels one by one): the ground track in km with the navigated track magnified about it, the
height, the horizontal and the vertical position and velocity errors on axes of their own,
the attitude errors, and a text panel.

Inputs are the matched rows of truth and navigation (tables.match_times) and their errors
(nav_errors.row_errors). The track is East and North of the start (the first truth row) on the
ellipsoid at the start, dlambda (R_E + h) cos phi and dphi (R_N + h) (eq. 3.7). The navigated
track is drawn as truth + k (navigation - truth), the horizontal error of errors.csv magnified
k times (k = 1, 2, 5, 10, ...) so that it spans about TRACK_ERROR_FRACTION of the track.
"""

import math
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from ins_sim.constants import KM_M
from ins_sim.nav.earth import position_errors_m
from ins_sim.report import plots

FIGURE_IN = (16.0, 17.5)
GRID_MARGINS = {
    "left": 0.055,
    "right": 0.985,
    "bottom": 0.035,
    "top": 0.895,
    "wspace": 0.2,
    "hspace": 0.5,
}
NOTE_WIDTH = 110
"""Characters per line of the text panel at its font of 7.5 pt (plots.fit_text widens the
lines as it shrinks the font)."""
LEGEND_TOP = 0.958
"""Top of the figure's legend of the phases, in figure fractions (below the title)."""
TITLE_PAD_PT = 16.0
"""Room between a title and its axes for the phase strip."""
TRACK_ERROR_FRACTION = 0.08
"""The magnified horizontal error spans about this fraction of the track's extent."""
OFF_SCALE = 3.0
"""The height axis keeps to the truth when the navigation leaves its range by this many times
the range (the vertical error panel shows the rest)."""
TRUTH_STYLE = {"color": "black", "linewidth": 1.2, "label": "truth"}
NAV_STYLE = {"color": "tab:red", "linewidth": 1.0, "linestyle": "--"}
COLOURS = {
    "north": "tab:blue",
    "east": "tab:orange",
    "up": "tab:green",
    "horizontal": "black",
    "psi": "tab:blue",
    "theta": "tab:orange",
    "gamma": "tab:green",
}
NOTE_BOX = {"boxstyle": "round,pad=0.4", "facecolor": "white", "alpha": 0.9, "edgecolor": "0.6"}


@dataclass(frozen=True)
class TimeAxis:
    """The shared time axis: plotted times (tau = nav_time_s * factor), its label and unit,
    the phases (name, start, end) in navigation seconds and the lift-off (s, or None)."""

    tau: np.ndarray
    factor: float
    label: str
    spans: list
    liftoff_s: float | None

    @property
    def unit(self):
        return self.label.rpartition(", ")[2]


@dataclass(frozen=True)
class Overview:
    """The multi-panel Figure, its panels by name (Axes), and what the captions need of the
    drawing: the track's magnification, each error panel's display unit, whether the height
    axis keeps to the truth (altitude_clipped), the flight phases drawn (phases: plots.phases)."""

    figure: Figure
    panels: dict
    facts: dict


def time_axis(truth_rows, err, liftoff_s=None):
    """The TimeAxis of a result's errors."""
    nav_time_s = err["nav_time_s"].to_numpy()
    factor, label = plots.time_scale(nav_time_s)
    return TimeAxis(
        nav_time_s * factor, factor, label, plots.phases(truth_rows, nav_time_s), liftoff_s
    )


def magnification(error_m, extent_m):
    """k of 1, 2, 5, 10, 20, ... giving the largest ``error_m`` about TRACK_ERROR_FRACTION of
    ``extent_m``, or 1 when it is already that large."""
    if not error_m > 0.0 or not np.isfinite(error_m):
        return 1
    wanted = TRACK_ERROR_FRACTION * extent_m / error_m
    if wanted < 2.0:
        return 1
    decade = 10 ** math.floor(math.log10(wanted))
    return max(step * decade for step in (1, 2, 5) if step * decade <= wanted)


def track_m(rows, origin):
    """(east, north) in metres of the rows' positions from ``origin`` (a row with lat_deg,
    lon_deg, alt_m), on the ellipsoid at the origin."""
    north, east, _ = position_errors_m(
        float(origin["lat_deg"]),
        float(origin["lon_deg"]),
        float(origin["alt_m"]),
        rows["lat_deg"].to_numpy(),
        rows["lon_deg"].to_numpy(),
        rows["alt_m"].to_numpy(),
    )
    return east, north


def draw_track(ax, truth_rows, err, axis):
    """Ground track in km: truth, the navigation magnified about it, start, lift-off, ends."""
    plots.plain(ax)
    n = len(truth_rows)
    rows = plots.stride_index(n)
    if axis.liftoff_s is not None:
        liftoff = min(int(np.searchsorted(axis.tau, axis.liftoff_s * axis.factor)), n - 1)
        rows = np.union1d(rows, [liftoff])
    east, north = track_m(truth_rows.iloc[rows], truth_rows.iloc[0])
    extent_m = max(np.ptp(east), np.ptp(north), 1.0)
    k = magnification(float(np.nanmax(err["horizontal_m"].to_numpy())), extent_m)
    nav_east = east + k * err["east_m"].to_numpy()[rows]
    nav_north = north + k * err["north_m"].to_numpy()[rows]
    nav_label = "navigation" if k == 1 else f"navigation, error magnified ×{k:g}"
    ax.plot(east / KM_M, north / KM_M, **TRUTH_STYLE)
    ax.plot(nav_east / KM_M, nav_north / KM_M, label=nav_label, **NAV_STYLE)
    marks = [(0, "o", "tab:green", "start")]
    if axis.liftoff_s is not None:
        marks.append((int(np.searchsorted(rows, liftoff)), "^", "tab:blue", "lift-off"))
    marks.append((len(east) - 1, "s", "black", "end, truth"))
    for i, marker, colour, label in marks:
        ax.plot(
            east[i] / KM_M,
            north[i] / KM_M,
            marker=marker,
            color=colour,
            label=label,
            linestyle="none",
            markersize=7,
        )
    ax.plot(
        nav_east[-1] / KM_M,
        nav_north[-1] / KM_M,
        marker="x",
        color="tab:red",
        linestyle="none",
        markersize=8,
        label="end, navigation",
    )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East of start, km")
    ax.set_ylabel("North of start, km")
    ax.set_title("Ground track" if k == 1 else f"Ground track (navigation error ×{k:g})")
    ax.legend(fontsize=8, loc="best")
    return k


def _time_panel(ax, axis, title):
    plots.plain(ax)
    plots.shade_phases(ax, axis.spans, axis.factor)
    plots.mark_liftoff(ax, axis.liftoff_s, axis.factor)
    ax.set_xlabel(axis.label)
    ax.set_title(title, pad=TITLE_PAD_PT if axis.spans else None)
    ax.set_xlim(axis.tau[0], axis.tau[-1] if axis.tau[-1] > axis.tau[0] else axis.tau[0] + 1)


def draw_altitude(ax, truth_rows, nav_rows, axis):
    """Height above the ellipsoid, truth and navigation; the axis keeps to the truth when the
    navigation runs far off it (a note says so)."""
    _time_panel(ax, axis, "Altitude")
    truth_m = truth_rows["alt_m"].to_numpy()
    nav_m = nav_rows["alt_m"].to_numpy()
    ax.plot(*plots.envelope(axis.tau, truth_m), **TRUTH_STYLE)
    ax.plot(*plots.envelope(axis.tau, nav_m), label="navigation", **NAV_STYLE)
    low, high = float(np.min(truth_m)), float(np.max(truth_m))
    span = max(high - low, 10.0)
    clipped = bool(
        len(nav_m)
        and (
            np.nanmin(nav_m) < low - OFF_SCALE * span or np.nanmax(nav_m) > high + OFF_SCALE * span
        )
    )
    if clipped:
        ax.set_ylim(low - 0.1 * span, high + 0.1 * span)
        ax.text(
            0.5,
            0.5,
            "the navigated height leaves these axes:\nsee the vertical error",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=8,
            bbox=NOTE_BOX,
        )
    ax.set_ylabel("height above ellipsoid, m")
    ax.legend(fontsize=8, loc="lower right")
    return clipped


def draw_errors(ax, axis, err, columns, kind, quantity, title, note=None):
    """Error columns of ``err`` against time in a display unit of ``kind`` (plots.UNITS);
    columns: [(column, legend label, colour)]; ``note`` (text) goes in a box in the panel."""
    _time_panel(ax, axis, title)
    values = [err[c].to_numpy() for c, _, _ in columns]
    unit, factor = plots.display_unit(
        kind, [np.nanmax(np.abs(v)) if len(v) else 0.0 for v in values]
    )
    for v, (_, label, colour) in zip(values, columns):
        x, y = plots.envelope(axis.tau, v)
        ax.plot(x, y * factor, color=colour, linewidth=0.9, label=label)
    ax.axhline(0.0, color="gray", linewidth=0.6)
    ax.set_ylabel(f"{quantity}, {unit}")
    ax.legend(fontsize=8, loc="best", ncol=len(columns))
    if note:
        ax.text(
            0.015,
            0.95,
            note,
            transform=ax.transAxes,
            ha="left",
            va="top",
            fontsize=7.5,
            bbox=NOTE_BOX,
            zorder=5,
        )
    return unit


def _column(name, label):
    return (name, label, COLOURS[label.split()[-1]])


PANELS = {
    "horizontal": (
        [
            _column("north_m", "north"),
            _column("east_m", "east"),
            _column("horizontal_m", "horizontal"),
        ],
        "length",
        "horizontal position error",
        "Horizontal position error (navigation - truth)",
    ),
    "vertical": (
        [_column("up_m", "up")],
        "length",
        "vertical position error",
        "Vertical position error (navigation - truth)",
    ),
    "velocity": (
        [_column("v_east_mps", "east"), _column("v_north_mps", "north")],
        "speed",
        "horizontal velocity error",
        "Horizontal velocity error (navigation - truth)",
    ),
    "vertical_velocity": (
        [_column("v_up_mps", "up")],
        "speed",
        "vertical velocity error",
        "Vertical velocity error (navigation - truth)",
    ),
    "attitude": (
        [
            _column("psi_arcmin", "heading psi"),
            _column("theta_arcmin", "pitch theta"),
            _column("gamma_arcmin", "roll gamma"),
        ],
        "angle",
        "attitude error",
        "Attitude error (navigation - truth)",
    ),
}
"""The error panels: (columns, kind of unit, y label, title)."""
LAYOUT = (
    ("track", "altitude"),
    ("horizontal", "vertical"),
    ("velocity", "vertical_velocity"),
    ("attitude", "notes"),
)
"""Panels of report.png by row, left and right."""


def overview_figure(truth_rows, nav_rows, err, title, notes, liftoff_s=None, vertical_note=None):
    """The Overview of a result: LAYOUT's panels, the phases named in a legend under the
    ``title``, ``notes`` (lines, wrapped to fit, the summary table's kept whole) in the text
    panel, ``vertical_note`` in the vertical panel."""
    axis = time_axis(truth_rows, err, liftoff_s)
    fig = plots.new_figure(FIGURE_IN, GRID_MARGINS)
    grid = fig.add_gridspec(len(LAYOUT), 2)
    panels = {}
    for row, names in enumerate(LAYOUT):
        for col, name in enumerate(names):
            panels[name] = fig.add_subplot(grid[row, col])
    facts = {
        "magnification": draw_track(panels["track"], truth_rows, err, axis),
        "altitude_clipped": draw_altitude(panels["altitude"], truth_rows, nav_rows, axis),
        "units": {},
        "phases": axis.spans,
    }
    for name, (columns, kind, quantity, panel_title) in PANELS.items():
        note = vertical_note if name == "vertical" else None
        facts["units"][name] = draw_errors(
            panels[name], axis, err, columns, kind, quantity, panel_title, note
        )
    text = panels.pop("notes")
    text.axis("off")
    notes_text = text.text(
        0.0,
        1.0,
        "",
        va="top",
        ha="left",
        family="monospace",
        fontsize=7.5,
        transform=text.transAxes,
    )
    plots.fit_text(fig, notes_text, notes, NOTE_WIDTH)
    fig.suptitle(title, y=0.99)
    handles = plots.phase_legend_handles(axis.spans, liftoff_s, axis.factor, axis.unit)
    if handles:
        fig.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, LEGEND_TOP),
            ncol=min(len(handles), 6),
            fontsize=8.5,
            frameon=False,
            title="flight phases, numbered in the strip above each time plot",
            title_fontsize=8.5,
        )
    return Overview(fig, panels, facts)
