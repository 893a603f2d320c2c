"""The report of a navigation result: a self-contained ``report.html`` and the multi-panel
``report.png`` (panels.overview_figure).

The page holds the summary table of scoring, the flight's phases with their targets (the
legend of the plots' numbered bands), each panel of report.png with a paragraph on what it
shows, and the settings as tables: the flight (run.json), the sensor errors of the log
navigated, the navigator's. It links to nothing outside itself: no scripts, fonts, style
sheets or images by URL; the panels are PNG data cut from the one drawing of report.png.

Every HTML page of the package (report, compare, allan, grade, class grades, Monte Carlo) is
built here from the Jinja2 templates in ``report/templates``, autoescaped: ``base.html``, the
one layout, and the macros of ``parts.html`` (table, figure, paragraph, heading), each
rendered to Markup that the layout places as it is.
"""

import base64
import struct
from pathlib import Path

import jinja2
from matplotlib.colors import to_hex

from ins_sim.report import bands, captions, panels, plots, text
from ins_sim.report import settings_tables as st

STYLE = """
body { font-family: sans-serif; max-width: 100em; margin: 1em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; vertical-align: top; }
td.num { text-align: right; font-family: monospace; }
td.wrap { min-width: 6em; overflow-wrap: anywhere; }
th { background: #eee; text-align: left; }
.panels { display: grid; grid-template-columns: repeat(auto-fit, minmax(36em, 1fr)); gap: 1.5em; }
img { max-width: 100%; height: auto; }
figure { margin: 0 0 1em; }
figcaption { font-size: 0.92em; line-height: 1.35; }
"""
PANEL_TITLES = {
    "track": "Ground track",
    "altitude": "Altitude",
    "horizontal": "Horizontal position error",
    "vertical": "Vertical position error",
    "velocity": "Horizontal velocity error",
    "vertical_velocity": "Vertical velocity error",
    "attitude": "Attitude error",
}
"""The page's panels, in order, and their headings."""


def sensor_errors_of(settings, navigation):
    """{name: entry} of run.json's sensor errors of the log navigated (None: the ideal log)."""
    entries = settings.get("sensor_errors") or {}
    chosen = {
        k: v
        for k, v in entries.items()
        if isinstance(v, dict) and v.get("imu") == navigation.get("imu")
    }
    return chosen or None


TEMPLATES = jinja2.Environment(
    loader=jinja2.FileSystemLoader(Path(__file__).resolve().parent / "templates"),
    autoescape=True,
    trim_blocks=True,
    lstrip_blocks=True,
    keep_trailing_newline=True,
    undefined=jinja2.StrictUndefined,
)
"""The pages' templates, autoescaped: text is escaped unless it is Markup of a macro."""
PARTS = TEMPLATES.get_template("parts.html").module


def html_table(
    header, rows, numeric_from=None, styles=None, classes=None, links=None, break_underscores=False
):
    """An HTML table (Markup) of strings; cells from column ``numeric_from`` on are
    right-aligned numbers; ``classes`` maps a column to its cells' CSS class, ``styles`` and
    ``links`` (row, column) to a cell's CSS style and the address it links to;
    ``break_underscores`` lets the header break after its underscores."""
    classes = dict(classes or {})
    if numeric_from is not None:
        width = max([len(header)] + [len(r) for r in rows])
        classes.update({k: "num" for k in range(numeric_from, width) if k not in classes})
    return PARTS.table(header, rows, classes, styles or {}, links or {}, break_underscores)


def paragraph(words, bold=False):
    """A paragraph (Markup) of plain text."""
    return PARTS.paragraph(words, bold)


def heading(words):
    """A sub-heading (h3, Markup) of plain text."""
    return PARTS.heading(words)


def png_size(png):
    """(width, height) in pixels of PNG bytes, from the IHDR chunk (PNG specification, 11.2.2)."""
    return struct.unpack(">II", png[16:24])


def img(png, alt):
    """An <img> (Markup) holding the PNG bytes as a data URI, at the PNG's native size (the
    page's style shrinks it, never stretches it, to a narrower window)."""
    return PARTS.img(base64.b64encode(png).decode("ascii"), *png_size(png), alt)


def figure(png, caption, lead=""):
    """A <figure> (Markup) of the PNG bytes at native size and its caption (``lead`` in bold
    before)."""
    return PARTS.figure(base64.b64encode(png).decode("ascii"), *png_size(png), caption, lead)


def document(title, sections):
    """A whole HTML document from base.html: sections are (heading, blocks), the blocks a
    Markup or a list of them (paragraph, html_table, figure, ...)."""
    return TEMPLATES.get_template("base.html").render(
        title=title,
        style=jinja2.filters.Markup(STYLE),
        sections=[(h, [b] if isinstance(b, str) else list(b)) for h, b in sections],
    )


def summary_html(summary):
    """The summary table and the drift-rate line (a list of Markup)."""
    header, rows = text.table(summary)
    intro = (
        f"Navigation minus truth over {summary['nav_time_s']:g} s of navigation "
        f"(t = {summary['t_start_s']:.2f} s to {summary['t_end_s']:.2f} s, {summary['samples']} "
        "samples)."
    )
    return [
        paragraph(intro),
        html_table(header, rows, numeric_from=2),
        paragraph(text.drift_line(summary)),
    ]


def phases_html(settings, nav_t0_s, end_s, colours):
    """The table of the flight's phases, each number on its colour in the plots (Markup)."""
    rows = st.phase_rows(settings, nav_t0_s, end_s)
    if not rows:
        return paragraph("no phases recorded in run.json")
    styles = {
        (i, 0): f"background: {to_hex(colours[row[1]])}"
        for i, row in enumerate(rows)
        if row[1] in colours
    }
    return html_table(st.PHASE_HEADER, rows, styles=styles)


def settings_html(settings, navigation=None, nav_t0_s=None):
    """The settings as tables (a list of Markup): the flight, the sensor errors of the log
    navigated, and (with ``navigation``) the navigator's."""
    parts = [
        heading("Flight"),
        html_table(["setting", "value"], [list(r) for r in st.flight_rows(settings, nav_t0_s)])
        if settings
        else paragraph("no run.json beside the log"),
    ]
    if navigation is not None:
        parts.append(heading("Sensor errors of the log navigated"))
        chosen = sensor_errors_of(settings, navigation)
        if chosen is None:
            parts.append(paragraph("none: the ideal log"))
        for name, entry in (chosen or {}).items():
            rows = st.sensor_error_rows(entry.get("errors") or {})
            parts.append(paragraph(st.sensor_errors_line(name, entry)))
            parts.append(
                html_table(st.ERROR_HEADER, rows, numeric_from=2) if rows else paragraph("all zero")
            )
        parts.append(heading("Navigation"))
        parts.append(
            html_table(["setting", "value"], [list(r) for r in st.navigation_rows(navigation)])
        )
    return parts


def title_of(settings, navigation):
    scenario = settings.get("scenario") or "navigation"
    name = f" ({navigation['name']})" if navigation.get("name") else ""
    return f"{scenario}: method {navigation['method']}, gravity {navigation['gravity']}{name}"


def overview_notes(settings, navigation, summary):
    """The text panel of report.png: the settings that matter most (a line each, wrapped by
    the figure) and the summary."""
    flight = dict(st.flight_rows(settings, summary["t_start_s"]))
    nav = dict(st.navigation_rows(navigation))
    chosen = sensor_errors_of(settings, navigation)
    errors = "none (the ideal log)"
    if chosen:
        name, entry = next(iter(chosen.items()))
        terms = [
            f"{row[0]} {' '.join(row[2:])} {row[1]}"
            for row in st.sensor_error_rows(entry.get("errors") or {})
        ]
        errors = st.sensor_errors_line(name, entry) + ("; " + "; ".join(terms) if terms else "")
    truth_start = navigation.get("init") == "truth"
    start = nav["alignment"] if truth_start else f"alignment {nav.get('alignment', '-')}"
    lines = [
        f"aircraft {flight.get('aircraft', '-')}; method {nav['method']}, gravity "
        f"{nav['gravity']}, vertical {nav['vertical channel']}, {start}; "
        f"seed {flight.get('seed', '-')}",
        f"start {flight.get('start', '-')}; lift-off {flight.get('lift-off', 'none')}",
        f"sensor errors: {errors}",
    ]
    return lines + [""] + text.format_summary(summary)


def aided_html(err, aided, title):
    """The page's section of an aided navigation: what the filter ran with and its updates,
    the share of time each error lies inside 3 sigma (filter and smoother), and the picture
    of each error inside its band (bands.bands_png), as a list of blocks (Markup).
    ``aided``: app.aided_result.AidedPart."""
    from ins_sim.scoring.inside_sigma import K_SIGMA

    png = bands.bands_png(
        err,
        aided.filtered.sigma,
        aided.outages,
        aided.rejected_fix_t_s(),
        aided.shares or {},
        title,
        K_SIGMA,
    )
    columns = [p.column for p in bands.PANELS]
    rows = [
        [label] + ["-" if shares.get(c) is None else f"{100.0 * shares[c]:.1f}" for c in columns]
        for label, shares in (("filter", aided.shares), ("smoother", aided.smoothed_shares))
        if shares
    ]
    said = aided.setting_lines(full_path=False)
    caption = (
        f"Each error of errors.csv (black) inside plus and minus {K_SIGMA:g} times the sigma the "
        "filter reports for it (blue band, filter.csv); GNSS outages shaded orange, fixes the "
        "innovation gate rejected as dashed red lines. A consistent filter keeps each error "
        f"inside its band about 99.7 % of the time; the title of each panel gives the share."
    )
    return [
        *(paragraph(line) for line in said),
        paragraph(f"Share of time inside {K_SIGMA:g} sigma, %:"),
        html_table(["", *columns], rows, numeric_from=1),
        figure(png, caption, lead="What you see."),
    ]


def build(scored, settings, navigation, aided=None):
    """(report.html text, report.png bytes) of one scored result.

    scored: scoring.nav_errors.Scored (matched rows, errors, summary); settings: run.json (may
    be empty); navigation: the navigator's settings (method, gravity, vertical, align_s,
    init, name, imu); aided: app.aided_result.AidedPart of an aided navigation (its section
    of the page, aided_html), None for a plain one.
    """
    truth_rows, nav_rows, err, summary = (
        scored.truth_rows,
        scored.nav_rows,
        scored.errors,
        scored.summary,
    )
    title = title_of(settings, navigation)
    nav_time_s = err["nav_time_s"].to_numpy()
    liftoff_s = plots.liftoff_nav_s(settings, truth_rows, nav_time_s)
    note = captions.vertical_note(err, settings, navigation)
    overview = panels.overview_figure(
        truth_rows,
        nav_rows,
        err,
        title,
        overview_notes(settings, navigation, summary),
        liftoff_s=liftoff_s,
        vertical_note=note,
    )
    png, cuts = plots.panel_pngs(overview.figure, overview.panels)
    words = captions.panel_captions(summary, overview.facts, note)
    figures = [figure(cuts[name], words[name], lead="What you see.") for name in PANEL_TITLES]
    colours = plots.phase_colours(overview.facts["phases"])
    page_text = document(
        title,
        [
            ("Errors against truth", summary_html(summary)),
            (
                "Flight phases",
                phases_html(settings, summary["t_start_s"], summary["t_end_s"], colours),
            ),
            ("Plots", PARTS.panels(figures)),
            *(
                []
                if aided is None
                else [
                    (
                        "Aided navigation: errors and the filter's sigma",
                        aided_html(err, aided, title),
                    )
                ]
            ),
            ("Settings", settings_html(settings, navigation, summary["t_start_s"])),
        ],
    )
    return page_text, png
