"""The Monte Carlo's page: ``montecarlo.png`` (the envelopes of every error, a few individual
realizations and the covariance model's +-1 sigma and +-3 sigma about its mean) and the
self-contained ``montecarlo.html`` with the table at the end and the settings."""

import numpy as np

from ins_sim.analysis.covariance import OUTPUTS
from ins_sim.montecarlo.realization import ERRORS
from ins_sim.montecarlo.statistics import end_rows
from ins_sim.report import page, plots, settings_tables

GRID_MARGINS = {
    "left": 0.06,
    "right": 0.98,
    "bottom": 0.05,
    "top": 0.93,
    "wspace": 0.18,
    "hspace": 0.38,
}
"""Margins of the Monte Carlo figure's grid of panels."""

SHOWN_RUNS = 5
"""Individual realizations drawn in each panel."""
PANELS = (
    ("north_m", "north position", "length"),
    ("east_m", "east position", "length"),
    ("up_m", "vertical position", "length"),
    ("v_east_mps", "east velocity", "speed"),
    ("v_north_mps", "north velocity", "speed"),
    ("v_up_mps", "vertical velocity", "speed"),
    ("psi_arcmin", "heading psi", "angle"),
    ("theta_arcmin", "pitch theta", "angle"),
    ("gamma_arcmin", "roll gamma", "angle"),
    ("horizontal_m", "horizontal position", "length"),
    ("velocity_mps", "velocity |dV|", "speed"),
)
"""Panels of montecarlo.png: (error column, quantity, kind of unit of plots.UNITS: each panel
in the unit its largest magnitude reads in, km for positions from 10 km)."""
LEGEND_FONT_PT = 10.0
"""The figure's one legend, in the grid's free cell."""


def _panel(ax, stats, series, name, quantity, kind):
    factor, time_label = plots.time_scale(stats["nav_time_s"].to_numpy())
    t = stats["nav_time_s"].to_numpy() * factor
    e = ERRORS.index(name)
    shown = series[:SHOWN_RUNS, :, e]
    columns = [c for c in stats.columns if c.startswith(f"{name}_")]
    unit, scale = plots.display_unit(
        kind, np.concatenate([shown.ravel()] + [stats[c].to_numpy() for c in columns])
    )
    for k in range(len(shown)):
        ax.plot(t, shown[k] * scale, color="0.6", linewidth=0.6, label="runs" if k == 0 else None)
    if name in OUTPUTS:
        mean = stats[f"{name}_mean"].to_numpy() * scale
        std = stats[f"{name}_std"].to_numpy() * scale
        ax.fill_between(t, mean - std, mean + std, color="tab:blue", alpha=0.25, linewidth=0)
        ax.plot(t, mean, color="tab:blue", linewidth=1.0, label="Monte Carlo mean, +-1 sigma")
        p95 = stats[f"{name}_p95"].to_numpy() * scale
        ax.plot(t, p95, color="tab:blue", linestyle="--", linewidth=0.8, label="|e| 95 %")
        ax.plot(t, -p95, color="tab:blue", linestyle="--", linewidth=0.8)
        if f"{name}_std_model" in stats:
            centre = stats[f"{name}_mean_model"].to_numpy() * scale
            model = stats[f"{name}_std_model"].to_numpy() * scale
            for k, style, text in ((1, "-", "model +-1 sigma"), (3, ":", "model +-3 sigma")):
                ax.plot(
                    t,
                    centre + k * model,
                    color="tab:red",
                    linestyle=style,
                    linewidth=0.9,
                    label=text,
                )
                ax.plot(t, centre - k * model, color="tab:red", linestyle=style, linewidth=0.9)
    else:
        for p, style in ((50, "-"), (95, "--"), (99, ":")):
            ax.plot(
                t,
                stats[f"{name}_p{p}"].to_numpy() * scale,
                color="tab:blue",
                linestyle=style,
                linewidth=1.0,
                label=f"{p} % of runs below (magnitudes)",
            )
    ax.set_xlabel(time_label)
    ax.set_ylabel(f"{quantity}, {unit}")
    plots.plain(ax)


def figure(stats, series, title):
    """The multi-panel Figure of montecarlo.png, one legend (of every line drawn) in the
    grid's free cell."""
    fig = plots.new_figure((16.0, 15.0), GRID_MARGINS)
    grid = fig.add_gridspec(4, 3)
    handles = {}
    for k, (name, quantity, kind) in enumerate(PANELS):
        ax = fig.add_subplot(grid[k // 3, k % 3])
        _panel(ax, stats, series, name, quantity, kind)
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    free = fig.add_subplot(grid[len(PANELS) // 3, len(PANELS) % 3])
    free.axis("off")
    free.legend(
        list(handles.values()), list(handles), loc="center", fontsize=LEGEND_FONT_PT, frameon=False
    )
    fig.suptitle(title)
    return fig


def html_page(summary, png, title):
    """montecarlo.html: the table at the end, the settings and the figure, self-contained."""
    n_runs, t_end = summary["runs"], summary["statistics"]["at_nav_time_s"][-1]
    intro = page.paragraph(
        f"{n_runs} realizations of the sensor errors, navigated and scored against truth; "
        f"the values at the end of navigation ({t_end:g} s). Percentiles are of the error's "
        "magnitude; the model is the linearised navigator's covariance "
        "(docs/montecarlo.md)."
    )
    header = ["error", "unit", "mean", "std", "model std", "std / model", "|e| 95 %", "|e| 99 %"]
    table = page.html_table(header, end_rows(summary["statistics"]), numeric_from=2)
    settings = {k: v for k, v in summary.items() if k != "statistics"}
    rows = [[key, value] for key, value in settings_tables.dotted_rows(settings)]
    caption = "Envelopes of the errors: realizations, Monte Carlo statistics and the model."
    figure_html = page.figure(png, caption)
    return page.document(
        title,
        [
            ("At the end of navigation", [intro, table]),
            ("Envelopes", figure_html),
            ("Settings", page.html_table(["setting", "value"], rows)),
        ],
    )
