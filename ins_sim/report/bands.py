"""The picture of an aided navigation's consistency: each error of errors.csv (navigation minus
truth) inside the band of plus and minus K_SIGMA times the sigma the filter reports for it
(filter.csv), with the outages of the GNSS fixes shaded and the fixes the innovation gate
rejected marked, one panel per error (position north, east, up; velocity east, north, up;
attitude psi, theta, gamma), titled with the share of time the error lies inside its band
(scoring.inside_sigma).

Times are navigation times (s from the first navigated sample), as in report.png: a file's
t_s less the offset of errors.csv's first row; the band covers the navigated times only (not
the fine alignment's before them). The error and its band share one display unit
(plots.UNITS); the y axis spans the error and the band up to their Y_QUANTILE, so that the
filter's large starting sigma does not flatten the rest of the run.
"""

from dataclasses import dataclass

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ins_sim.report import plots

FIGURE_IN = (16.0, 11.0)
MARGINS = {"left": 0.06, "right": 0.985, "bottom": 0.06, "top": 0.9, "wspace": 0.25, "hspace": 0.5}
Y_QUANTILE = 0.99
"""The y axis reaches this quantile of |error| and of K_SIGMA sigma, with Y_ROOM to spare."""
Y_ROOM = 1.15
BAND_STYLE = {"color": "tab:blue", "alpha": 0.22, "linewidth": 0}
ERROR_STYLE = {"color": "black", "linewidth": 0.8}
OUTAGE_STYLE = {"color": "tab:orange", "alpha": 0.18, "linewidth": 0}
REJECTED_STYLE = {"color": "tab:red", "linewidth": 0.7, "linestyle": "--"}
TIME_SLACK_S = 1e-4
"""The band is drawn over the grid's times within the navigated ones, to this slack (s): the
fine alignment's sigmas before them are not the navigation's."""


@dataclass(frozen=True)
class BandPanel:
    """One panel: the error column of errors.csv, its sigma column of filter.csv, the kind of
    its unit (plots.UNITS) and its title."""

    column: str
    sigma_column: str
    kind: str
    title: str


PANELS = (
    BandPanel("north_m", "sigma_north_m", "length", "north position error"),
    BandPanel("east_m", "sigma_east_m", "length", "east position error"),
    BandPanel("up_m", "sigma_up_m", "length", "up position error"),
    BandPanel("v_east_mps", "sigma_v_east_mps", "speed", "east velocity error"),
    BandPanel("v_north_mps", "sigma_v_north_mps", "speed", "north velocity error"),
    BandPanel("v_up_mps", "sigma_v_up_mps", "speed", "up velocity error"),
    BandPanel("psi_arcmin", "sigma_psi_arcmin", "angle", "heading error psi"),
    BandPanel("theta_arcmin", "sigma_theta_arcmin", "angle", "pitch error theta"),
    BandPanel("gamma_arcmin", "sigma_gamma_arcmin", "angle", "roll error gamma"),
)
"""The panels row by row (three columns)."""


def _y_limit(error, band):
    """Half-height of a panel's y axis (held units): Y_ROOM times the larger Y_QUANTILE of
    |error| and of the band; 1 when neither has a finite positive value."""
    values = [np.abs(error[np.isfinite(error)]), band[np.isfinite(band)]]
    peaks = [float(np.quantile(v, Y_QUANTILE)) for v in values if v.size]
    peak = max(peaks, default=0.0)
    return Y_ROOM * peak if peak > 0.0 else 1.0


def bands_figure(err, sigma, outages_s, rejected_t_s, shares, title, k_sigma):
    """The Figure of PANELS.

    err: errors.csv's rows (t_s, nav_time_s and the error columns); sigma: filter.csv's rows
    (t_s and the sigma columns); outages_s: [(start, end)] of t_s without fixes; rejected_t_s:
    the t_s of the gated fixes; shares: {column: share inside k_sigma sigma, or None};
    k_sigma: the band's half-width in sigmas.
    """
    nav_time_s = err["nav_time_s"].to_numpy(dtype=float)
    offset_s = float(err["t_s"].iloc[0] - nav_time_s[0]) if len(err) else 0.0
    factor, label = plots.time_scale(nav_time_s)
    tau = nav_time_s * factor
    sigma_t_s = sigma["t_s"].to_numpy(dtype=float)
    shown = (
        (sigma_t_s >= err["t_s"].iloc[0] - TIME_SLACK_S)
        & (sigma_t_s <= err["t_s"].iloc[-1] + TIME_SLACK_S)
        if len(err)
        else np.zeros(len(sigma_t_s), dtype=bool)
    )
    sigma_tau = (sigma_t_s[shown] - offset_s) * factor
    fig = plots.new_figure(FIGURE_IN, MARGINS)
    grid = fig.add_gridspec(3, 3)
    for i, panel in enumerate(PANELS):
        ax = fig.add_subplot(grid[i // 3, i % 3])
        plots.plain(ax)
        error = err[panel.column].to_numpy(dtype=float)
        band = k_sigma * sigma[panel.sigma_column].to_numpy(dtype=float)[shown]
        unit, scale = plots.display_unit(panel.kind, [_y_limit(error, band) / Y_ROOM])
        index = plots.stride_index(len(band))
        ax.fill_between(sigma_tau[index], -band[index] * scale, band[index] * scale, **BAND_STYLE)
        for start_s, end_s in outages_s:
            ax.axvspan((start_s - offset_s) * factor, (end_s - offset_s) * factor, **OUTAGE_STYLE)
        for t_s in rejected_t_s:
            ax.axvline((t_s - offset_s) * factor, **REJECTED_STYLE)
        x, y = plots.envelope(tau, error)
        ax.plot(x, y * scale, **ERROR_STYLE)
        limit = _y_limit(error, band) * scale
        ax.set_ylim(-limit, limit)
        if len(tau):
            ax.set_xlim(tau[0], tau[-1] if tau[-1] > tau[0] else tau[0] + 1.0)
        share = shares.get(panel.column)
        inside = "-" if share is None else f"{100.0 * share:.1f} %"
        ax.set_title(f"{panel.title}: {inside} inside", fontsize=10)
        ax.set_ylabel(unit)
        ax.set_xlabel(label)
    handles = [
        Line2D([], [], label="navigation - truth", **ERROR_STYLE),
        Patch(label=f"+/-{k_sigma:g} sigma of the filter", **BAND_STYLE),
        Patch(label="GNSS outage", **OUTAGE_STYLE),
        Line2D([], [], label="fix rejected by the gate", **REJECTED_STYLE),
    ]
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.955), ncol=4)
    fig.suptitle(title, y=0.99)
    return fig


def bands_png(err, sigma, outages_s, rejected_t_s, shares, title, k_sigma):
    """The PNG bytes of bands_figure."""
    return plots.png_bytes(
        bands_figure(err, sigma, outages_s, rejected_t_s, shares, title, k_sigma)
    )
