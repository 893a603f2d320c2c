"""The Monte Carlo's page: ``montecarlo.png`` (the envelopes of every error, a few individual
realizations and the covariance model's +-1 sigma and +-3 sigma about its mean) and the
self-contained ``montecarlo.html`` with the table at the end and the settings."""

import html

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
    ("north_m", "north position, m"),
    ("east_m", "east position, m"),
    ("up_m", "vertical position, m"),
    ("v_east_mps", "east velocity, m/s"),
    ("v_north_mps", "north velocity, m/s"),
    ("v_up_mps", "vertical velocity, m/s"),
    ("psi_arcmin", "heading psi, arcmin"),
    ("theta_arcmin", "pitch theta, arcmin"),
    ("gamma_arcmin", "roll gamma, arcmin"),
    ("horizontal_m", "horizontal position, m"),
    ("velocity_mps", "velocity |dV|, m/s"),
)


def _panel(ax, stats, series, name, label):
    factor, time_label = plots.time_scale(stats["nav_time_s"].to_numpy())
    t = stats["nav_time_s"].to_numpy() * factor
    e = ERRORS.index(name)
    for k in range(min(SHOWN_RUNS, len(series))):
        ax.plot(t, series[k, :, e], color="0.6", linewidth=0.6, label="runs" if k == 0 else None)
    if name in OUTPUTS:
        mean, std = stats[f"{name}_mean"].to_numpy(), stats[f"{name}_std"].to_numpy()
        ax.fill_between(t, mean - std, mean + std, color="tab:blue", alpha=0.25, linewidth=0)
        ax.plot(t, mean, color="tab:blue", linewidth=1.0, label="Monte Carlo mean, +-1 sigma")
        p95 = stats[f"{name}_p95"].to_numpy()
        ax.plot(t, p95, color="tab:blue", linestyle="--", linewidth=0.8, label="|e| 95 %")
        ax.plot(t, -p95, color="tab:blue", linestyle="--", linewidth=0.8)
        centre = stats[f"{name}_mean_model"].to_numpy()
        model = stats[f"{name}_std_model"].to_numpy()
        for k, style, text in ((1, "-", "model +-1 sigma"), (3, ":", "model +-3 sigma")):
            ax.plot(
                t, centre + k * model, color="tab:red", linestyle=style, linewidth=0.9, label=text
            )
            ax.plot(t, centre - k * model, color="tab:red", linestyle=style, linewidth=0.9)
    else:
        for p, style in ((50, "-"), (95, "--"), (99, ":")):
            ax.plot(
                t,
                stats[f"{name}_p{p}"].to_numpy(),
                color="tab:blue",
                linestyle=style,
                linewidth=1.0,
                label=f"{p} % of runs below",
            )
    ax.set_xlabel(time_label)
    ax.set_ylabel(label)
    ax.legend(fontsize=6, loc="upper left")
    ax.grid(True, linewidth=0.4, alpha=0.6)


def figure(stats, series, title):
    """The multi-panel Figure of montecarlo.png."""
    fig = plots.new_figure((16.0, 15.0), GRID_MARGINS)
    grid = fig.add_gridspec(4, 3)
    for k, (name, label) in enumerate(PANELS):
        _panel(fig.add_subplot(grid[k // 3, k % 3]), stats, series, name, label)
    fig.suptitle(title)
    return fig


def html_page(summary, png, title):
    """montecarlo.html: the table at the end, the settings and the figure, self-contained."""
    n_runs, t_end = summary["runs"], summary["statistics"]["at_nav_time_s"][-1]
    intro = (
        f"<p>{n_runs} realizations of the sensor errors, navigated and scored against truth; "
        f"the values at the end of navigation ({t_end:g} s). Percentiles are of the error's "
        "magnitude; the model is the linearised navigator's covariance "
        "(docs/montecarlo.md).</p>"
    )
    header = ["error", "unit", "mean", "std", "model std", "std / model", "|e| 95 %", "|e| 99 %"]
    table = page.html_table(header, end_rows(summary["statistics"]), numeric_from=2)
    settings = {k: v for k, v in summary.items() if k != "statistics"}
    rows = [[key, value] for key, value in settings_tables.dotted_rows(settings)]
    caption = "Envelopes of the errors: realizations, Monte Carlo statistics and the model."
    figure_html = (
        f"<figure>{page.img(png, caption)}<figcaption>{html.escape(caption)}</figcaption></figure>"
    )
    return page.document(
        title,
        [
            ("At the end of navigation", intro + table),
            ("Envelopes", figure_html),
            ("Settings", page.html_table(["setting", "value"], rows)),
        ],
    )
