"""Plots and the report (issues 4 and 14): produced for a short flight and for a one-hour log,
the HTML self-contained and holding the summary table, the settings as tables (no raw JSON)
and a paragraph per panel; the figure's panels are the issue's (track in km with the error
magnified, horizontal and vertical errors on their own axes, velocity in cm/s when small), and
``navigate`` writes them beside nav.csv."""

import base64
import io
import itertools
import re
import struct

import numpy as np
import pytest
from circle import circle_truth
from matplotlib.colors import to_hex, to_rgb
from matplotlib.image import imread
from matplotlib.text import Text

from ins_sim import cli
from ins_sim.exceptions import naming_parameters
from ins_sim.files import runs, tables
from ins_sim.nav.vertical import free_error_m
from ins_sim.parameters import flag
from ins_sim.report import captions, panels, plots
from ins_sim.report import page as report_page
from ins_sim.scoring import nav_errors
from ins_sim.sensors.error_model import DESCRIPTIONS, MATRICES

SETTINGS = {
    "scenario": "circle (synthetic)",
    "aircraft": "737",
    "start": {"lat_deg": 55.7, "lon_deg": 37.6, "alt_m": 3000.0},
    "align_s": 180.0,
    "imu": {"rate_hz": 100.0},
    "seed": 7,
    "phases": [
        {
            "name": "lap 1",
            "start_s": 180.0,
            "kind": "turn",
            "targets": {"turn_deg": -360.0, "bank_deg": 34.2, "max_s": 400.0},
        },
    ],
    "liftoff": None,
    "sensor_errors": {
        "biased": {
            "imu": "imu-biased.txt",
            "seed": 7,
            "preset": None,
            "errors": {"gyro_bias_dph": [0.036, 0.0, 0.0], "accel_bias_mps2": [0.0, 1e-3, 0.0]},
        },
        "other": {"imu": "imu-other.txt", "seed": 7, "preset": "tactical", "errors": {}},
    },
}
NAVIGATION = {
    "method": "manual",
    "gravity": "somigliana",
    "align_s": 180.0,
    "vertical": "free",
    "name": "test",
    "imu": "imu-biased.txt",
}
UNIT_LABEL = re.compile(r", (km|m|cm|mm|s|min|m/s|cm/s|mm/s|deg|arcmin|arcsec)$")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
PANEL_TITLES = {
    "horizontal": "Horizontal position error (navigation - truth)",
    "vertical": "Vertical position error (navigation - truth)",
    "velocity": "Horizontal velocity error (navigation - truth)",
    "vertical_velocity": "Vertical velocity error (navigation - truth)",
    "attitude": "Attitude error (navigation - truth)",
    "altitude": "Altitude",
}


def scored_pair(duration_s, up_m=None):
    """Truth of a circling aircraft and a navigation drifting from it, matched and scored;
    ``up_m(tau)`` replaces the navigation's height error."""
    truth = circle_truth(55.7, 37.6, 3000.0, 6000.0, 200.0, duration_s, t0_s=180.0)
    nav = truth.drop(columns="phase").copy()
    tau = nav["t_s"].to_numpy() - nav["t_s"].iloc[0]
    nav["lat_deg"] += 1e-6 * tau
    nav["alt_m"] += 0.1 * tau if up_m is None else up_m(tau)
    nav["v_north_mps"] += 1e-3 * tau
    nav["psi_deg"] = (nav["psi_deg"] + 1e-5 * tau + 180.0) % 360.0 - 180.0
    truth_rows, nav_rows = tables.match_times(truth, nav)
    err = nav_errors.errors(truth, nav)
    return truth_rows, nav_rows, err, nav_errors.summarise(err)


@pytest.fixture(scope="module", params=[120.0, 3600.0], ids=["short", "one-hour"])
def scored(request):
    return scored_pair(request.param)


@pytest.fixture(scope="module")
def built(scored):
    return report_page.build(nav_errors.Scored(*scored), SETTINGS, NAVIGATION)


@pytest.fixture(scope="module")
def overview(scored):
    truth_rows, nav_rows, err, _ = scored
    return panels.overview_figure(truth_rows, nav_rows, err, "t", ["n"])


def png_size(data):
    assert data[:8] == PNG_MAGIC
    return struct.unpack(">II", data[16:24])


SUMMARY_QUANTITIES = (
    ("horizontal_m", "horizontal position", "m"),
    ("north_m", "north position", "m"),
    ("east_m", "east position", "m"),
    ("up_m", "vertical position", "m"),
    ("velocity_mps", "velocity |dV|", "m/s"),
    ("v_east_mps", "east velocity", "m/s"),
    ("v_north_mps", "north velocity", "m/s"),
    ("v_up_mps", "vertical velocity", "m/s"),
    ("psi_arcmin", "heading psi", "arcmin"),
    ("theta_arcmin", "pitch theta", "arcmin"),
    ("gamma_arcmin", "roll gamma", "arcmin"),
)
"""The rows of the summary table (scoring/nav_errors.py): column of errors.csv, what it is and
its unit, which is also the unit shown."""
MARKS_MIN = (1, 5, 10, 30, 60)
"""Navigation times the summary quotes (issue 4), when the run reaches them to a sample."""


def cells(values):
    """Numbers as the summary table shows one quantity (report/text.py): 3 decimals, or as
    many as keep 2 significant digits of its smallest nonzero magnitude, up to 6, beyond which
    all in exponent form."""
    nonzero = [abs(v) for v in values if v != 0.0]
    decimals = 3 if not nonzero else max(3, 1 - int(np.floor(np.log10(min(nonzero)))))
    spec = f".{decimals}f" if decimals <= 6 else ".1e"
    return [f"{v:{spec}}" for v in values]


def expected_summary_table(err):
    """(header, rows) of the summary table made here from the errors with numpy: the last
    sample, the largest magnitude, the root mean square, and the sample nearest each mark the
    run reaches to within one sample interval."""
    t = err["nav_time_s"].to_numpy()
    dt = np.median(np.diff(t))
    marks = []
    for m in MARKS_MIN:
        k = int(np.argmin(np.abs(t - 60.0 * m)))
        if abs(t[k] - 60.0 * m) <= dt + 1e-9:
            marks.append((m, k))
    header = ["error", "unit", "end", "max |.|", "RMS"] + [f"{m} min" for m, _ in marks]
    rows = []
    for column, label, unit in SUMMARY_QUANTITIES:
        x = err[column].to_numpy()
        figures = [x[-1], np.abs(x).max(), np.sqrt(np.mean(np.square(x)))]
        rows.append([label, unit] + cells(figures + [x[k] for _, k in marks]))
    return header, rows


def expected_drift_line(err):
    """The drift-rate line: the horizontal error at the end over the navigation time, in
    km/h and international nautical miles (1852 m) per hour."""
    t_s = err["nav_time_s"].iloc[-1]
    rate_mps = err["horizontal_m"].iloc[-1] / t_s
    return (
        f"horizontal drift rate {rate_mps * 3.6:.3f} km/h = {rate_mps * 3600.0 / 1852.0:.3f} "
        f"nmi/h (horizontal error at the end / {t_s:g} s of navigation)"
    )


def decoded(png):
    """The RGB pixels (rows from the top, values 0-1) of PNG bytes, decoded by Pillow through
    matplotlib.image.imread."""
    return imread(io.BytesIO(png), format="png")[..., :3]


DARK = 0.25
"""A pixel whose brightest channel is below this is an Axes' frame (black spines) or text."""


def frames(rgb, min_side_px=150):
    """(top, bottom, left, right) rows and columns of every Axes frame drawn in an image: two
    dark vertical runs at least ``min_side_px`` long starting on the same row, joined at the
    top and at the bottom by rows dark all the way between them. Found from the pixels only."""
    dark = rgb.max(axis=2) < DARK
    padded = np.pad(dark, ((1, 1), (0, 0))).astype(np.int8)
    steps = np.diff(padded, axis=0)
    sides = []
    for x in range(dark.shape[1]):
        starts, ends = np.flatnonzero(steps[:, x] == 1), np.flatnonzero(steps[:, x] == -1)
        sides += [(x, a, b) for a, b in zip(starts, ends) if b - a >= min_side_px]
    across = np.cumsum(np.pad(dark, ((0, 0), (1, 0))), axis=1)
    found = set()
    for left, top_l, end_l in sides:
        for right, top_r, end_r in sides:
            if right - left < min_side_px or abs(top_r - top_l) > 2:
                continue
            full = (across[:, right + 1] - across[:, left]) >= 0.98 * (right + 1 - left)
            rows = np.flatnonzero(full[: min(end_l, end_r)])
            rows = rows[rows >= min(top_l, top_r)]
            if len(rows) and rows[0] <= max(top_l, top_r) + 1 and rows[-1] - rows[0] >= min_side_px:
                found.add((int(rows[0]), int(rows[-1]), left, right))
    return sorted(found)


def visible_text(page):
    """The page without its style sheet and image data: what a reader sees as text."""
    page = re.sub(r"<style>.*?</style>", "", page, flags=re.DOTALL)
    return re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", page)


@pytest.mark.xdist_group("report")
def test_html_is_self_contained_and_holds_the_table(scored, built):
    page, _ = built
    assert page.startswith("<!DOCTYPE html>")
    stripped = re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", page)
    assert not re.search(
        r"(https?:|//|<link|<script|<iframe|@import|url\()", stripped, flags=re.IGNORECASE
    )
    sources = re.findall(r'src="([^"]*)"', page)
    assert len(sources) == len(report_page.PANEL_TITLES) == 7
    assert all(s.startswith("data:image/png;base64,") for s in sources)
    for s in sources:
        width, height = png_size(base64.b64decode(s.split(",", 1)[1]))
        assert width >= 700 and height >= 300  # a panel cut whole from the 1600 px figure
    _, _, err, _ = scored
    header, rows = expected_summary_table(err)
    assert "<tr>" + "".join(f"<th>{h}</th>" for h in header) + "</tr>" in page
    for row in rows:
        cells = [f"<td>{c}</td>" for c in row[:2]] + [f'<td class="num">{c}</td>' for c in row[2:]]
        assert "<tr>" + "".join(cells) + "</tr>" in page, row
    assert expected_drift_line(err) in page
    assert page.count("<b>What you see.</b>") == 7


@pytest.mark.xdist_group("report")
def test_html_has_the_settings_as_tables_and_no_raw_json(built):
    page, _ = built
    shown = visible_text(page)
    assert not re.search(r"[\[\]{}]|\bnull\b|\bNone\b|\bTrue\b|\bFalse\b", shown)
    for row in (
        ("scenario", "circle (synthetic)"),
        ("aircraft", "737"),
        ("start", "55.7000000 deg N, 37.6000000 deg E, 3000.00 m above the ellipsoid"),
        ("alignment", "180 s"),
        ("IMU", "100 Hz"),
        ("gravity", "somigliana"),
        ("method", "manual"),
        ("vertical channel", "free"),
        ("log navigated", "imu-biased.txt"),
    ):
        assert f"<td>{row[0]}</td><td>{row[1]}</td>" in page, row
    # the sensor errors of the log navigated, one row per term with its unit, z1 z2 z3
    assert (
        '<td>constant gyro bias</td><td>deg/h</td><td class="num">0.036</td>'
        '<td class="num">0</td><td class="num">0</td>' in page
    )
    assert '<td>constant accelerometer bias</td><td>m/s^2</td><td class="num">0</td>' in page
    assert "imu-other.txt" not in page  # only the errors of the log navigated
    # the phases as rows with their targets, the number on the plots' colour
    colour = to_hex(plots.PHASE_COLOURS[0])
    assert (
        f'<td style="background: {colour}">1</td><td>lap 1</td><td>turn</td><td>180.00</td>'
        "<td>0.00</td>" in page
    )
    assert "<td>turn -360 deg, bank 34.2 deg, within 400 s</td>" in page


@pytest.mark.xdist_group("report")
def test_report_png_is_the_multi_panel_figure(built):
    """report.png decoded: 16 x 17.5 in at 100 dpi, seven framed panels on a grid of four rows
    of two equal cells, the eighth cell (bottom right) text without a frame (docs/report.md),
    and each panel of the page cut whole out of this one drawing, pixel for pixel."""
    page, png = built
    assert png_size(png) == (1600, 1750)
    rgb = decoded(png)
    found = frames(rgb)
    assert len(found) == 7, found
    rows = sorted({(top, bottom) for top, bottom, _, _ in found})
    columns = sorted({(left, right) for _, _, left, right in found})
    assert len(rows) == 4 and len(columns) == 2, found
    assert found == sorted(
        (r + c) for r in rows for c in columns if (r, c) != (rows[3], columns[1])
    )
    heights = {bottom - top for top, bottom in rows}
    widths = {right - left for left, right in columns}
    assert max(heights) - min(heights) <= 1 and max(widths) - min(widths) <= 1
    assert min(widths) > 0.4 * 1600 and min(heights) > 0.15 * 1750
    assert columns[0][1] < columns[1][0] and all(a[1] < b[0] for a, b in itertools.pairwise(rows))
    (top, bottom), (left, right) = rows[3], columns[1]
    text_cell = rgb[top : bottom + 1, left : right + 1].max(axis=2) < DARK
    assert text_cell.sum() > 2000  # the settings and the summary in monospace
    assert not text_cell.all(axis=1).any() and not text_cell.all(axis=0).any()  # no frame

    cuts = [decoded(base64.b64decode(s)) for s in re.findall(r'src="data:[^,]*,([^"]*)"', page)]
    order = [r + c for r in rows for c in columns][:7]  # the page's panels, row by row
    assert len(cuts) == len(order) == len(report_page.PANEL_TITLES)
    for cut, (top, bottom, left, right) in zip(cuts, order):
        (c_top, c_bottom, c_left, c_right), *more = frames(cut)
        assert not more and (c_bottom - c_top, c_right - c_left) == (bottom - top, right - left)
        y0, x0 = top - c_top, left - c_left
        assert y0 >= 0 and x0 >= 0
        np.testing.assert_array_equal(cut, rgb[y0 : y0 + cut.shape[0], x0 : x0 + cut.shape[1]])


def every_error_pair(duration_s):
    """Like scored_pair, but every error the report draws grows at a rate and sign of its own
    (north up, east down, height, each velocity and angle), so that no line of a panel lies
    on another or on the zero line."""
    truth = circle_truth(55.7, 37.6, 3000.0, 6000.0, 200.0, duration_s, t0_s=180.0)
    nav = truth.drop(columns="phase").copy()
    tau = nav["t_s"].to_numpy() - nav["t_s"].iloc[0]
    for column, rate in (
        ("lat_deg", 1e-6),
        ("lon_deg", -1.8e-6),
        ("alt_m", 0.1),
        ("v_east_mps", -2e-3),
        ("v_north_mps", 1e-3),
        ("v_up_mps", 1e-4),
        ("theta_deg", -0.5e-5),
        ("gamma_deg", 2e-5),
    ):
        nav[column] += rate * tau
    nav["psi_deg"] = (nav["psi_deg"] + 1e-5 * tau + 180.0) % 360.0 - 180.0
    truth_rows, nav_rows = tables.match_times(truth, nav)
    err = nav_errors.errors(truth, nav)
    return truth_rows, nav_rows, err, nav_errors.summarise(err)


DRAWN = (
    ("track", {"tab:red": 0.15}),  # the navigated track, magnified, about a circle of 12 km
    ("altitude", {"black": 0.8, "tab:red": 0.4}),  # truth and navigation
    ("horizontal", {"tab:blue": 0.4, "tab:orange": 0.4}),  # north, east
    ("vertical", {"tab:green": 0.4}),  # up
    ("velocity", {"tab:orange": 0.4, "tab:blue": 0.4}),  # east, north
    ("vertical_velocity", {"tab:green": 0.4}),  # up
    ("attitude", {"tab:blue": 0.4, "tab:orange": 0.4, "tab:green": 0.4}),  # psi, theta, gamma
)
"""The panels of report.png row by row and, for each line they draw, its colour and the least
fraction of the panel's width it spans. A time plot's line runs the whole axis (it may hide
behind another line, the legend or a note in places); a legend's sample of the colour is
about 25 px, 4 % of a panel; the track spans the circle flown."""
COLOUR_TOLERANCE = 0.15
"""Largest difference per channel (0-1) from a line's colour for a pixel to be of that line."""


@pytest.mark.xdist_group("report")
def test_every_panel_of_report_png_draws_its_lines():
    """Each framed panel of report.png, found in the pixels, holds the lines it is there for,
    in their colours, drawn across it."""
    _, png = report_page.build(nav_errors.Scored(*every_error_pair(120.0)), SETTINGS, NAVIGATION)
    rgb = decoded(png)
    found = frames(rgb)
    assert len(found) == len(DRAWN)
    for (name, lines), (top, bottom, left, right) in zip(DRAWN, found):
        inside = rgb[top + 2 : bottom - 1, left + 2 : right - 1]
        for colour, least in lines.items():
            near = np.abs(inside - np.array(to_rgb(colour))).max(axis=2) < COLOUR_TOLERANCE
            spanned = near.any(axis=0).mean()
            assert spanned >= least, (name, colour, spanned)


@pytest.mark.xdist_group("report")
def test_panels_are_titled_and_labelled_with_units(scored, overview):
    _, _, err, _ = scored
    fig = overview.figure
    for ax in fig.axes:
        if not ax.axison:
            continue
        assert UNIT_LABEL.search(ax.get_xlabel()), ax.get_xlabel()
        assert UNIT_LABEL.search(ax.get_ylabel()), ax.get_ylabel()
        assert ax.get_title()
    for name, title in PANEL_TITLES.items():
        assert overview.panels[name].get_title() == title
    track = overview.panels["track"]
    assert track.get_xlabel() == "East of start, km" and track.get_ylabel() == "North of start, km"
    minutes = err["nav_time_s"].iloc[-1] > plots.MINUTES_AFTER_S
    assert overview.panels["horizontal"].get_xlabel().endswith(", min" if minutes else ", s")
    # the figure's legend names each lap by its number in the strip
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend[:2] == ["1 lap 1", "2 lap 2"] if minutes else legend == ["1 lap 1"]


@pytest.mark.xdist_group("report")
def test_velocity_reads_in_cm_per_s_when_small(scored, overview):
    """0.12 m/s after 120 s reads 12 cm/s; 3.6 m/s after an hour reads in m/s."""
    _, _, err, _ = scored
    peak_mps = max(err["v_east_mps"].abs().max(), err["v_north_mps"].abs().max())
    unit, factor = ("m/s", 1.0) if peak_mps >= 1.0 else ("cm/s", 100.0)
    ax = overview.panels["velocity"]
    assert ax.get_ylabel() == f"horizontal velocity error, {unit}"
    north = next(line for line in ax.get_lines() if line.get_label() == "north")
    assert np.max(north.get_ydata()) == pytest.approx(err["v_north_mps"].max() * factor, rel=1e-12)


@pytest.mark.xdist_group("report")
def test_horizontal_and_vertical_errors_have_their_own_axes(overview, scored):
    _, _, err, _ = scored
    for name, column in (("horizontal", "horizontal_m"), ("vertical", "up_m")):
        low, high = overview.panels[name].get_ylim()
        data = err[column].to_numpy()
        span = max(data.max(), 0.0) - min(data.min(), 0.0)
        assert high - low <= 1.2 * span, name  # the panel's scale is its own data's


@pytest.mark.xdist_group("report")
def test_track_magnifies_the_error_about_the_truth(overview, scored):
    """The dashed track is truth + k (nav - truth): at the end its offset from the truth's end
    is k times the error of errors.csv, and k brings it to 3-8 % of the track's extent."""
    _, _, err, _ = scored
    ax = overview.panels["track"]
    lines = {line.get_label(): line for line in ax.get_lines()}
    truth = lines["truth"]
    (nav_label,) = [label for label in lines if label.startswith("navigation")]
    k = overview.facts["magnification"]
    assert nav_label == (f"navigation, error magnified ×{k:g}" if k > 1 else "navigation")
    nav = lines[nav_label]
    d_east_km = nav.get_xdata()[-1] - truth.get_xdata()[-1]
    d_north_km = nav.get_ydata()[-1] - truth.get_ydata()[-1]
    assert d_east_km * 1000.0 == pytest.approx(k * err["east_m"].iloc[-1], rel=1e-9)
    assert d_north_km * 1000.0 == pytest.approx(k * err["north_m"].iloc[-1], rel=1e-9)
    extent_km = max(np.ptp(truth.get_xdata()), np.ptp(truth.get_ydata()))
    shown = k * err["horizontal_m"].max() / 1000.0 / extent_km
    assert (0.4 * panels.TRACK_ERROR_FRACTION <= shown <= panels.TRACK_ERROR_FRACTION) or k == 1


@pytest.mark.xdist_group("report")
def test_plotted_lines_are_decimated_but_keep_the_ends(scored, overview):
    _, _, err, _ = scored
    ax = overview.panels["horizontal"]
    assert ax.get_ylabel() == "horizontal position error, m"
    horizontal = next(line for line in ax.get_lines() if line.get_label() == "horizontal")
    y = horizontal.get_ydata()
    assert len(y) <= plots.MAX_POINTS + 1
    assert y[-1] == pytest.approx(err["horizontal_m"].iloc[-1], abs=0.0)
    assert np.max(y) == err["horizontal_m"].max()


def test_a_diverging_free_channel_is_explained():
    """A height error dh = b/w^2 (cosh(w t) - 1) (nav.vertical.free_error_m) with b = 2e-4
    m/s^2 over an hour: the vertical panel's note quotes b = 20 mGal back; a baro mode has
    no note."""
    b_mps2 = 2e-4
    truth_rows, nav_rows, err, _ = scored_pair(3600.0, lambda t: free_error_m(b_mps2, t))
    settings = dict(SETTINGS, versions={"jsbsim": "1.3.3"})
    note = captions.vertical_note(err, settings, NAVIGATION)
    assert "free vertical channel diverges" in note and "task 4.3" in note
    quoted = re.search(r"b = ([-+0-9.e]+) m/s\^2 = ([-+0-9.e]+) mGal", note.replace("\n", " "))
    assert float(quoted.group(1)) == pytest.approx(b_mps2, rel=2e-3)  # 3 digits quoted
    assert float(quoted.group(2)) == pytest.approx(20.0, rel=2e-3)
    said = note.replace("\n", " ")
    assert "Somigliana" in said and "gravity jsbsim" in said and "vertical baro2" in said
    with naming_parameters(flag):  # as the command line names its parameters: by its flags
        said = captions.vertical_note(err, settings, NAVIGATION).replace("\n", " ")
    assert "Cure: --vertical baro2 or baro3 (an altimeter) or --gravity jsbsim." in said
    assert captions.vertical_note(err, settings, dict(NAVIGATION, vertical="baro3")) is None

    drawn = panels.overview_figure(truth_rows, nav_rows, err, "t", ["n"], vertical_note=note)
    texts = [t.get_text() for t in drawn.panels["vertical"].texts]
    assert note in texts
    assert drawn.panels["vertical"].get_ylabel() == "vertical position error, km"
    assert drawn.facts["altitude_clipped"]


def test_the_note_on_an_ideal_log_blames_the_navigator_not_a_sensor():
    """The same runaway on a run's own imu.txt made with exact increments (run.json
    imu.increments): no sensor error is in that log, so the note names the navigator's own
    errors, not an accelerometer bias; on a corrupted log of the same run it names the bias."""
    _, _, err, _ = scored_pair(3600.0, lambda t: free_error_m(2e-4, t))
    settings = dict(SETTINGS, imu={"rate_hz": 100.0, "increments": "exact"})
    ideal = captions.vertical_note(err, settings, dict(NAVIGATION, imu="imu.txt"))
    said = ideal.replace("\n", " ")
    assert "the log is ideal" in said and "accelerometer bias" not in said
    corrupted = captions.vertical_note(err, settings, NAVIGATION).replace("\n", " ")
    assert "a vertical accelerometer bias" in corrupted and "ideal" not in corrupted
    integrating = dict(SETTINGS, imu={"rate_hz": 100.0, "increments": "integrating"})
    bare = captions.vertical_note(err, integrating, dict(NAVIGATION, imu="imu.txt"))
    assert "a vertical accelerometer bias" in bare.replace("\n", " ")


def test_liftoff_from_run_json_or_weight_on_wheels():
    truth_rows, _, err, _ = scored_pair(60.0)
    nav_time_s = err["nav_time_s"].to_numpy()
    assert plots.liftoff_nav_s({"liftoff": {"t_s": 200.0}}, truth_rows, nav_time_s) == 20.0
    wow = truth_rows.assign(wow=(truth_rows["t_s"] < 212.5).astype(int))
    assert plots.liftoff_nav_s({}, wow, nav_time_s) == pytest.approx(32.5, abs=1e-9)
    assert plots.liftoff_nav_s({"liftoff": None}, truth_rows, nav_time_s) is None


def test_envelope_keeps_a_one_sample_spike():
    x = np.arange(360_000) / 100.0
    y = np.sin(x / 100.0)
    y[123_457] = 5.0
    y[200_001] = -4.0
    xd, yd = plots.envelope(x, y)
    assert len(xd) <= plots.MAX_POINTS + 1
    assert yd.max() == 5.0 and xd[np.argmax(yd)] == x[123_457]
    assert yd.min() == -4.0 and xd[np.argmin(yd)] == x[200_001]
    assert np.all(np.diff(xd) >= 0.0) and xd[-1] == x[-1]


def test_phases_are_the_truths_named_intervals():
    truth_rows, _, err, _ = scored_pair(300.0)  # laps of 188.5 s at 200 m/s, 6 km radius
    spans = plots.phases(truth_rows, err["nav_time_s"].to_numpy())
    assert [s[0] for s in spans] == ["lap 1", "lap 2"]
    lap_s = 2 * np.pi * 6000.0 / 200.0
    assert spans[0][1] == 0.0 and spans[1][1] == pytest.approx(lap_s, abs=0.01)
    assert plots.phases(truth_rows.drop(columns="phase"), err["nav_time_s"].to_numpy()) == []
    colours = plots.phase_colours([(f"p{k}", k, k + 1) for k in range(12)])
    assert len(set(colours.values())) == 12  # distinct colours for a dozen phases


def test_report_is_deterministic():
    pair = scored_pair(60.0)
    assert report_page.build(nav_errors.Scored(*pair), SETTINGS, NAVIGATION) == report_page.build(
        nav_errors.Scored(*pair), SETTINGS, NAVIGATION
    )


@pytest.fixture(scope="module")
def stationary_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("runs") / "rest"
    assert cli.main(["stationary", "--out", str(run), "--duration-s", "240"]) == 0
    return run


@pytest.mark.xdist_group("navigate")
def test_navigate_writes_the_scoring_files(stationary_run, capsys):
    assert cli.main(["navigate", str(stationary_run)]) == 0
    out = capsys.readouterr().out
    for name in ("nav.csv", "errors.csv", "summary.json", "report.html", "report.png"):
        assert (stationary_run / name).is_file(), name
    assert "horizontal position" in out and "nmi/h" in out
    summary = tables.read_json(stationary_run / "summary.json")
    err = tables.read_csv(stationary_run / "errors.csv", required=nav_errors.ERROR_COLUMNS)
    assert summary["navigation"]["method"] == "manual" and summary["truth_csv"] == "truth.csv"
    assert summary["samples"] == len(err) == len(tables.read_csv(stationary_run / "nav.csv"))
    assert summary["errors"]["up_m"]["max_abs"] == pytest.approx(
        np.abs(err["up_m"]).max(), abs=1e-4
    )


@pytest.mark.xdist_group("navigate")
def test_navigate_name_and_no_report(stationary_run):
    assert (
        cli.main(
            [
                "navigate",
                str(stationary_run),
                "--name",
                "somi",
                "--gravity",
                "somigliana",
                "--no-report",
            ]
        )
        == 0
    )
    for name in ("nav-somi.csv", "errors-somi.csv", "summary-somi.json"):
        assert (stationary_run / name).is_file(), name
    assert (
        not (stationary_run / "report-somi.html").exists()
        and not (stationary_run / "report-somi.png").exists()
    )
    assert (
        tables.read_json(stationary_run / "summary-somi.json")["navigation"]["gravity"]
        == "somigliana"
    )


@pytest.mark.xdist_group("navigate")
def test_navigate_explains_a_runaway_vertical_channel(stationary_run, capsys):
    """A vertical accelerometer bias of 0.01 m/s^2 on the ideal log at rest: after 60 s the
    free channel is 18 m off and navigate says why, quoting the bias back (3 digits)."""
    assert cli.main(["corrupt", str(stationary_run), "--accel-bias-mps2", "0,0,0.01",
                     "--name", "vbias"]) == 0  # fmt: skip
    capsys.readouterr()
    assert cli.main(["navigate", str(stationary_run), "--imu", "imu-vbias.txt", "--name",
                     "vbias", "--no-report"]) == 0  # fmt: skip
    said = capsys.readouterr().out.replace("\n", " ")
    assert "The free vertical channel diverges" in said and "--vertical baro2" in said
    quoted = re.search(r"b = ([-+0-9.e]+) m/s\^2", said)
    assert float(quoted.group(1)) == pytest.approx(0.01, rel=2e-3)


@pytest.mark.xdist_group("navigate")
def test_navigate_refuses_a_bad_name(stationary_run, capsys):
    assert cli.main(["navigate", str(stationary_run), "--name", "../x"]) == 2
    assert "--name" in capsys.readouterr().err
    assert not (stationary_run.parent / "x.csv").exists()


def test_truth_of_another_time_is_refused_before_anything_is_written(tmp_path, capsys):
    run = tmp_path / "rest"
    assert cli.main(["stationary", "--out", str(run), "--duration-s", "200"]) == 0
    truth = tables.read_csv(run / runs.TRUTH_NAME)
    truth["t_s"] += 1000.0
    tables.write_csv(run / runs.TRUTH_NAME, truth)
    assert cli.main(["navigate", str(run)]) == 2
    err = capsys.readouterr().err
    assert (
        err.startswith(f"ins_sim: {run / runs.TRUTH_NAME}: starts at t = 1000.0000 s")
        and err.count("\n") == 1
    )
    assert not (run / runs.RESULT_FILES["nav"]).exists()


def _longest_settings():
    """SETTINGS whose navigated log has every sensor-error term set (the matrices full), the
    longest text report.png's settings panel can be given."""
    errors = {}
    for key in DESCRIPTIONS:
        errors[key] = (
            [[0.0 if i == j else 1.2345e-4 for j in range(3)] for i in range(3)]
            if key in MATRICES
            else [1.2345e-3, -2.3456e-3, 3.4567e-3]
        )
    entry = {"imu": "imu-everything-at-once.txt", "seed": 123456, "preset": "tactical"}
    return {
        **SETTINGS,
        "sensor_errors": {"everything-at-once": {**entry, "errors": errors}},
    }, {**NAVIGATION, "imu": "imu-everything-at-once.txt"}


def test_no_text_of_report_png_leaves_the_figure_whatever_the_settings(scored):
    """Every text box of the figure (settings panel, titles, labels, legends) inside it, for
    the longest settings text: every sensor-error term set."""
    truth_rows, nav_rows, err, summary = scored
    settings, navigation = _longest_settings()
    notes = report_page.overview_notes(settings, navigation, summary)
    assert sum(len(line) for line in notes) > 2000  # the long text this test is about
    drawn = panels.overview_figure(truth_rows, nav_rows, err, "t", notes)
    fig = drawn.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [
        (t.get_text()[:30], t.get_window_extent(renderer))
        for t in fig.findobj(Text)
        if t.get_visible() and t.get_text().strip()
    ]
    assert any(label.startswith("aircraft 737") for label, _ in boxes)
    outside = [
        label
        for label, b in boxes
        if b.x0 < -0.5 or b.y0 < -0.5 or b.x1 > fig.bbox.x1 + 0.5 or b.y1 > fig.bbox.y1 + 0.5
    ]
    assert outside == []


def test_pages_escape_what_they_are_given():
    """The templates autoescape: text with markup in it (a student's name, a note, a file
    name) is shown as typed, in the title, a paragraph, a table cell, a link and a caption;
    the layout's own markup is not escaped."""
    nasty = '<script>alert("x")</script> & Co'
    shown = "&lt;script&gt;alert(&#34;x&#34;)&lt;/script&gt; &amp; Co"
    png = plots.png_bytes(panels.plots.new_figure((1.0, 1.0), {}))
    text_ = report_page.document(
        nasty,
        [
            (nasty, report_page.paragraph(nasty)),
            (
                "table",
                [
                    report_page.html_table(
                        ["a_b", nasty],
                        [[nasty, "x"]],
                        links={(0, 1): nasty},
                        break_underscores=True,
                    ),
                    report_page.figure(png, nasty, lead=nasty),
                ],
            ),
        ],
    )
    assert "<script>" not in text_
    assert text_.count(shown) == 10  # title, h1, h2, p, th, td, href, alt, lead, caption
    assert f"<title>{shown}</title>" in text_ and f"<h1>{shown}</h1>" in text_
    assert "<th>a_<wbr>b</th>" in text_ and f'<a href="{shown}">x</a>' in text_
    assert text_.startswith("<!DOCTYPE html>") and "<style>" in text_
