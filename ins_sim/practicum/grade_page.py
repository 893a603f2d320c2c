"""The teacher's page of a graded trajectory, ``grade.html``: the verdict and the criteria,
the student's track over the flight's and the reference solution's, and the errors of the
student and of the references against the flight. Self-contained, as report.html
(report.page): plots embedded, no outside links.
"""

from matplotlib.ticker import ScalarFormatter

from ins_sim.constants import KM_M
from ins_sim.report import page, panels, plots, settings_tables
from ins_sim.report.text import formatter

TRACK_IN = (7.0, 6.0)
TRACK_MARGINS = {"left": 0.13, "right": 0.97, "bottom": 0.09, "top": 0.94}
PANEL_IN = (8.0, 3.6)
PANEL_MARGINS = {"left": 0.1, "right": 0.98, "bottom": 0.14, "top": 0.86}
"""Figure sizes (inches) and margins of the page's plots."""
STUDENT_STYLE = {"color": "tab:red", "linewidth": 1.1, "linestyle": "--", "label": "student"}
REFERENCE_COLOURS = {"manual": "tab:blue", "somigliana": "tab:green", "jsbsim": "tab:purple"}
PANELS = (
    ("horizontal_m", "horizontal position error, m", "Horizontal position error", 4),
    ("up_m", "height error, m", "Height error (student or reference - flight)", 4),
    ("velocity_mps", "velocity error |dV|, m/s", "Velocity error", 10),
    ("psi_arcmin", "heading error, arcmin", "Heading error psi", 10),
)
"""(errors column, axis label, title, columns the student's file needs)."""


def _style(ax, legend=True):
    for axis in (ax.xaxis, ax.yaxis):
        formatter = ScalarFormatter(useOffset=False)
        formatter.set_powerlimits(plots.TICK_POWER_LIMITS)
        axis.set_major_formatter(formatter)
    ax.grid(True, linewidth=0.4, alpha=0.6)
    if legend:
        ax.legend(fontsize=8, loc="best")


def track_figure(key, result):
    """The ground track in km East and North of the start (as report.png's): flight,
    reference (gravity of eq. 2.1) and student."""
    fig = plots.new_figure(TRACK_IN, TRACK_MARGINS)
    ax = fig.add_subplot()
    reference = key.references["manual"]
    truth = key.truth_at(reference["t_s"])
    origin = truth.iloc[0]
    lines = (
        (truth, panels.TRUTH_STYLE | {"label": "flight"}),
        (reference, {"color": REFERENCE_COLOURS["manual"], "linewidth": 1.0, "label": "reference"}),
        (result.rows, STUDENT_STYLE),
    )
    for rows, style in lines:
        east, north = (x / KM_M for x in panels.track_m(rows, origin))
        ax.plot(*plots.stride(east, north), **style)
        ax.plot(east[-1], north[-1], marker="s", color=style["color"], linestyle="none")
    ax.plot(0.0, 0.0, marker="o", color="tab:green", linestyle="none", label="start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East of start, km")
    ax.set_ylabel("North of start, km")
    ax.set_title("Ground track (squares: last rows)")
    _style(ax)
    return fig


def error_figure(key, result, column, ylabel, title):
    """One error of the student and of each reference against the flight, against time."""
    fig = plots.new_figure(PANEL_IN, PANEL_MARGINS)
    ax = fig.add_subplot()
    longest = max(key.reference_errors.values(), key=len)
    factor, label = plots.time_scale(longest["nav_time_s"].to_numpy())
    plots.shade_phases(ax, plots.phases(result.truth_rows, result.errors["nav_time_s"]), factor)
    for gravity, err in key.reference_errors.items():
        ax.plot(
            *plots.envelope(err["nav_time_s"].to_numpy() * factor, err[column].to_numpy()),
            color=REFERENCE_COLOURS.get(gravity),
            linewidth=0.8,
            label=f"reference, gravity {gravity}",
        )
    err = result.errors
    ax.plot(
        *plots.envelope(err["nav_time_s"].to_numpy() * factor, err[column].to_numpy()),
        **STUDENT_STYLE,
    )
    ax.axhline(0.0, color="gray", linewidth=0.6)
    ax.set_xlabel(label)
    ax.set_ylabel(ylabel)
    ax.set_title(title, pad=panels.TITLE_PAD_PT)
    _style(ax)
    return fig


def criteria_html(entries):
    """The criteria table: value, bound and how the bound was made, one number format a
    criterion (text.formatter)."""
    rows = []
    for e in entries:
        show = formatter([e["value"], e["bound"], e["base"]])
        rows.append(
            [
                e["name"],
                e["what"],
                show(e["value"]),
                show(e["bound"]),
                f"{e['factor']:g} x {show(e['base'])} + {e['margin']:g}",
                e["unit"],
                "pass" if e["pass"] else "FAIL",
            ]
        )
    header = ["criterion", "what", "value", "bound", "bound = factor x base + margin"]
    return page.html_table(header + ["unit", "result"], rows)


def references_html(document):
    """A table of the reference solutions' errors against the flight at their end, one
    number format a column."""
    names = ("horizontal_m", "up_m", "velocity_mps", "psi_arcmin")
    gravities = list(document["references"])
    values = [[document["references"][g]["errors"][n]["end"] for n in names] for g in gravities]
    shows = [formatter(column) for column in zip(*values)]
    rows = [
        [gravity] + [show(v) for show, v in zip(shows, row)]
        for gravity, row in zip(gravities, values)
    ]
    header = ["gravity", "horizontal, m", "height, m", "|dV|, m/s", "heading, arcmin"]
    return [
        page.paragraph(
            "The package's navigator (the manual's method) on the same log, errors against "
            "the flight at the end of the log."
        ),
        page.html_table(header, rows, numeric_from=1),
    ]


CAPTIONS = {
    "track": "Ground track, km East and North of the start: the flight (truth), the reference "
    "solution (the package's navigator, the manual's gravity) and the student's trajectory; "
    "squares mark the last rows.",
    "horizontal_m": "Horizontal position error against navigation time: the student's (red, "
    "dashed) and each reference solution's, over the flight's phases (shaded).",
    "up_m": "Height error against navigation time: the free vertical channel grows "
    "without bound, the same way in the student's and the references' solutions.",
    "velocity_mps": "Velocity error |dV| against navigation time, the student's and the "
    "references'.",
    "psi_arcmin": "Heading error psi against navigation time, in arcmin as in every table.",
}
"""The caption under each plot of grade.html."""


def build(key, result, title=None):
    """The text of grade.html of a Grade ``result`` of ``key``'s log: the verdict and the
    grader's hints (the lines ``grade`` prints after "hint:"), then the criteria."""
    d = result.document
    tr = d["trajectory"]
    title = title or f"Grade of {tr['path']}"
    verdict = "PASS" if result.passed else "FAIL"
    figures = [("track", track_figure(key, result))] + [
        (name, error_figure(key, result, name, ylabel, heading))
        for name, ylabel, heading, needs in PANELS
        if result.trajectory.columns >= needs
    ]
    images = [page.figure(plots.png_bytes(fig), CAPTIONS[name]) for name, fig in figures]
    facts = [
        ["file", tr["path"]],
        ["header", tr["header"] if tr["header"] is not None else "none"],
        ["rows, columns", f"{tr['rows']}, {tr['columns']}"],
        [
            "rows graded",
            f"{tr['rows_graded']}, t = {tr['t_first_s']:.2f} to {tr['t_last_s']:.2f} s",
        ],
        ["rows within the alignment, left out", str(tr["rows_in_alignment_left_out"])],
        ["criteria", d["criteria_file"]],
    ]
    run_rows = [list(item) for item in settings_tables.dotted_rows(d["run"])]
    return page.document(
        f"{title}: {verdict}",
        [
            (
                "Criteria",
                [
                    page.paragraph(verdict, bold=True),
                    *(page.paragraph(f"hint: {line}") for line in d["diagnosis"]),
                    criteria_html(result.criteria),
                ],
            ),
            ("Trajectory", page.html_table(["", ""], facts)),
            ("Errors against the flight", page.summary_html(d["student"])),
            ("Reference solutions", references_html(d)),
            ("Plots", images),
            ("Run", page.html_table(["setting", "value"], run_rows)),
        ],
    )
