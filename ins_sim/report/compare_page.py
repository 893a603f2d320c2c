"""The page, figure and table of ``compare`` (app.compare): several scored results of one
flight side by side (compare.html, compare.png).

Each panel of the figure reads on a log scale, magnitudes |error|, when the results' largest
magnitudes differ by more than LOG_RATIO (an ideal log beside a tactical IMU's), or always with
``log=True``; linear with ``log=False``.
"""

import numpy as np

from ins_sim.exceptions import named
from ins_sim.report import page, panels, plots, text
from ins_sim.scoring.nav_errors import drift_rates

TABLE_HEADER = [
    "result",
    "method",
    "gravity",
    "navigation, s",
    "horizontal end, m",
    "horizontal max, m",
    "horizontal RMS, m",
    "vertical end, m",
    "vertical max, m",
    "|dV| max, m/s",
    "heading max, arcmin",
    "drift, km/h",
    "drift, nmi/h",
]


COMPARE_PANELS = (
    ("horizontal_m", "length", "horizontal position error", "Horizontal position error"),
    ("up_m", "length", "vertical position error", "Vertical position error"),
    ("velocity_mps", "speed", "velocity error", "Velocity error |dV|"),
    ("psi_arcmin", "angle", "heading error", "Heading error"),
)
"""Panels of compare.png: (column, kind of unit, y label, title)."""
LOG_RATIO = 100.0
"""A panel turns to a log scale when the results' largest magnitudes differ by more than this."""
LOG_DECADES = 7
"""A log axis shows this many decades below the largest magnitude; smaller ones, zero
included, are drawn on that floor."""
COMPARE_MARGINS = {
    "left": 0.06,
    "right": 0.98,
    "bottom": 0.07,
    "top": 0.86,
    "wspace": 0.18,
    "hspace": 0.42,
}


def spread(peaks):
    """Ratio of the largest to the smallest of the results' peak magnitudes (inf when one is
    zero and another not, 1 when all are zero)."""
    peaks = np.asarray(peaks, dtype=float)
    if not np.any(peaks > 0.0):
        return 1.0
    return float(peaks.max() / peaks.min()) if peaks.min() > 0.0 else float("inf")


def compare_figure(results, truth_rows, title, log=None, liftoff_s=None):
    """One Figure of several results of one flight on common axes; results: [(label, err)].

    The time axis counts from the earliest start of navigation among the results, so that
    results aligned over different intervals line up; ``truth_rows`` (truth at the sample
    times of the longest result) gives the phases; ``log``: True, False or None (each panel
    by the spread of its results, LOG_RATIO). Returns (Figure, {column: log scale used}).
    """
    t0_s = min(float(err["t_s"].iloc[0]) for _, err in results)
    longest = max((err for _, err in results), key=len)
    factor, label = plots.time_scale(longest["t_s"].to_numpy() - t0_s)
    spans = plots.phases(truth_rows, longest["t_s"].to_numpy() - t0_s)
    fig = plots.new_figure((14.0, 9.0), COMPARE_MARGINS)
    grid = fig.add_gridspec(2, 2)
    scales = {}
    for k, (name, kind, quantity, panel_title) in enumerate(COMPARE_PANELS):
        ax = fig.add_subplot(grid[k // 2, k % 2])
        plots.plain(ax)
        plots.shade_phases(ax, spans, factor)
        plots.mark_liftoff(ax, liftoff_s, factor)
        values = [np.abs(err[name].to_numpy()) for _, err in results]
        peaks = [np.nanmax(v) if v.size else 0.0 for v in values]
        use_log = log if log is not None else spread(peaks) > LOG_RATIO
        unit, scale = plots.display_unit(kind, np.asarray(peaks))
        floor = max(peaks) * scale * 10.0**-LOG_DECADES
        use_log = bool(use_log) and floor > 0.0  # all zero: nothing to put on a log scale
        for (result_label, err), v in zip(results, values):
            y = np.maximum(v * scale, floor) if use_log else err[name].to_numpy() * scale
            ax.plot(
                *plots.envelope((err["t_s"].to_numpy() - t0_s) * factor, y),
                linewidth=0.9,
                label=result_label,
            )
        if use_log:
            ax.set_yscale("log")
            ax.set_ylim(bottom=floor)
        ax.set_xlabel(label)
        magnitude = use_log or name == "velocity_mps"
        ax.set_ylabel(f"|{quantity}|, {unit}" if magnitude else f"{quantity}, {unit}")
        ax.set_title(
            panel_title + (", log scale" if use_log else ""),
            pad=panels.TITLE_PAD_PT if spans else None,
        )
        ax.legend(fontsize=8, loc="best")
        scales[name] = use_log
    handles = plots.phase_legend_handles(spans, liftoff_s, factor, label.rpartition(", ")[2])
    if handles:
        fig.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, 0.955),
            ncol=min(len(handles), 6),
            fontsize=8,
            frameon=False,
        )
    fig.suptitle(title, y=0.99)
    return fig, scales


def table_rows(labels, results, summaries):
    """One row of strings per result (TABLE_HEADER), one number format a column
    (text.formatter)."""
    numbers = []
    for s in summaries:
        e = s["errors"]
        kmph, nmiph = drift_rates(s["drift_rate_mps"])
        numbers.append(
            [
                e["horizontal_m"]["end"],
                e["horizontal_m"]["max_abs"],
                e["horizontal_m"]["rms"],
                e["up_m"]["end"],
                e["up_m"]["max_abs"],
                e["velocity_mps"]["max_abs"],
                e["psi_arcmin"]["max_abs"],
                kmph,
                nmiph,
            ]
        )
    shows = [text.formatter(column) for column in zip(*numbers)]
    return [
        [
            label,
            "-" if r.config is None else r.config.method.label,
            "-" if r.config is None else r.config.gravity.label,
            f"{s['nav_time_s']:g}",
        ]
        + [show(v) for show, v in zip(shows, row)]
        for label, r, s, row in zip(labels, results, summaries, numbers)
    ]


def build(names, results, scored, log=None):
    """(compare.html text, compare.png bytes, the table's rows) of the results (scoring.compare
    Result, one flight) labelled ``names`` and scored (nav_errors.Scored each); ``log`` as
    compare_figure's."""
    summaries = [s.summary for s in scored]
    longest = max(scored, key=lambda s: len(s.errors))
    title = f"{scenario_of(results)}: {len(results)} navigation results compared"
    liftoff_s = plots.liftoff_nav_s(
        results[0].settings,
        longest.truth_rows,
        longest.truth_rows["t_s"].to_numpy() - min(float(s.errors["t_s"].iloc[0]) for s in scored),
    )
    figure, scales = compare_figure(
        [(n, s.errors) for n, s in zip(names, scored)],
        longest.truth_rows,
        title,
        log=log,
        liftoff_s=liftoff_s,
    )
    png = plots.png_bytes(figure)
    rows = table_rows(names, results, summaries)
    details = [
        block
        for label, r, s in zip(names, results, summaries)
        for block in [page.heading(label), page.paragraph(str(r.nav_path)), *page.summary_html(s)]
    ]
    flight = page.settings_html(results[0].settings)
    logged = [panel_title for name, *_, panel_title in COMPARE_PANELS if scales[name]]
    reading = (
        [
            page.paragraph(
                "Panels on a log scale (magnitudes): "
                + ", ".join(logged)
                + f"; results differing by more than {LOG_RATIO:g} times read so, magnitudes "
                f"below 1e-{LOG_DECADES} of the largest (zero included) on the axis' floor "
                f"(compare {named('log')}, {named('no_log')} to choose)."
            )
        ]
        if logged
        else []
    )
    page_text = page.document(
        title,
        [
            ("Results", page.html_table(TABLE_HEADER, rows, numeric_from=3)),
            (
                "Errors against truth",
                [*reading, page.img(png, "errors of the results against time")],
            ),
            ("Each result", details),
            ("Flight", flight),
        ],
    )
    return page_text, png, rows


def scenario_of(results):
    """What a comparison's title names: the first result's scenario, else its truth file."""
    return results[0].settings.get("scenario") or str(results[0].truth_path)
