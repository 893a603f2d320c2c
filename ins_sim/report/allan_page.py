"""The figure and page of the ``allan`` command (app.allan): each channel's measured Allan
deviation with its confidence interval, the curve its settings predict and the settings' terms
one by one, and the table of fitted terms against the settings."""

import numpy as np

from ins_sim.analysis import allan_fit
from ins_sim.analysis.allan_log import CHANNELS, NOT_DETECTED, TERM_NAMES, term_unit
from ins_sim.report import page, plots

TERM_LABELS = {
    "quantum": "quantisation (slope -1)",
    "white": "white noise (slope -1/2)",
    "markov": "bias instability (Gauss-Markov)",
    "walk": "rate random walk (slope +1/2)",
}
COMPONENT_COLOURS = ("tab:blue", "tab:orange", "tab:green")
FIGURE_MARGINS = {
    "left": 0.06,
    "right": 0.98,
    "bottom": 0.1,
    "top": 0.9,
    "wspace": 0.18,
    "hspace": 0.38,
}


def _terms(ax, tau_s, preset):
    """The settings' terms one by one (the first axis of the panel), thin grey lines."""
    for k, (term, style) in enumerate(zip(allan_fit.TERMS, (":", "-.", "-", "--"))):
        coefficients = np.zeros(4)
        coefficients[k] = preset.coefficients[k]
        if coefficients[k] > 0.0:
            ax.plot(
                tau_s,
                allan_fit.model_deviation(coefficients, preset.markov_time_s, tau_s),
                style,
                color="0.55",
                linewidth=0.8,
                label=TERM_LABELS[term],
            )


def figure(curve, models, presets, title):
    fig = plots.new_figure((14.0, 6.0), FIGURE_MARGINS)
    for panel, (sensor, unit) in enumerate((("gyro", "deg/h"), ("accel", "m/s^2"))):
        ax = fig.add_subplot(1, 2, panel + 1)
        for k, channel in enumerate(CHANNELS):
            if not channel.startswith(sensor):
                continue
            colour = COMPONENT_COLOURS[k % 3]
            sigma = curve.adev[:, k]
            ax.errorbar(
                curve.tau_s,
                sigma,
                yerr=sigma * curve.half_width,
                fmt="o",
                ms=3,
                color=colour,
                elinewidth=0.6,
                label=f"{channel} measured",
            )
            if np.any(models[channel] > 0.0):
                ax.plot(
                    curve.tau_s,
                    models[channel],
                    "--",
                    color=colour,
                    label=f"{channel} settings' model",
                )
            if k % 3 == 0:
                _terms(ax, curve.tau_s, presets[channel])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cluster time tau, s")
        ax.set_ylabel(f"Allan deviation, {unit}")
        ax.grid(True, which="both", linewidth=0.4, alpha=0.6)
        ax.legend(fontsize=7)
    fig.suptitle(title)
    return fig


def html_page(fit, title, png, ideal_name, dt_s):
    """allan.html of an analysis.allan_log.LogFit: the fitted terms against the settings, and
    the figure ``png``."""
    header = ["channel", "term", "unit", "fitted", "settings"]
    html_rows = [
        [
            row["channel"],
            term,
            term_unit(row["channel"], term),
            _shown(row[f"{term}_fitted"], NOT_DETECTED),
            _shown(row[f"{term}_settings"]),
        ]
        for row in fit.rows
        for term in TERM_NAMES
    ]
    return page.document(
        title,
        [
            (
                "Fitted terms against the settings",
                [
                    page.paragraph(
                        f"The sensor errors alone (the log minus {ideal_name}) over the first "
                        f"{fit.samples * dt_s:g} s at rest; white: angle or velocity random "
                        "walk, markov: the Gauss-Markov bias instability and its correlation "
                        "time, walk: rate random walk (docs/montecarlo.md, 'Allan deviation of "
                        "a log'); "
                        f"{NOT_DETECTED}: the fitted term lies within "
                        f"{allan_fit.DETECTION_SE:g} standard errors of zero, a term the data "
                        "do not support."
                    ),
                    page.html_table(header, html_rows, numeric_from=3),
                ],
            ),
            ("Allan deviation", page.img(png, title)),
        ],
    )


def _shown(x, missing="none"):
    return missing if x is None else f"{x:.4g}"
