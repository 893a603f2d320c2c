"""Building blocks of the report's pictures: decimation, time axes, display units, flight
phases as numbered bands, lift-off, and PNG bytes of a figure or of one panel cut from it.

Figures are ``matplotlib.figure.Figure`` objects on their own Agg canvas: nothing here touches
pyplot or the user's backend, so the module is safe headless and in notebooks. Long runs are
decimated to the minimum and maximum of each of MAX_POINTS / 2 buckets, so that a one-hour,
360 000-sample run keeps its peaks and envelope. A figure is drawn once; the HTML page's
panels are cut from that drawing (panel_pngs), not drawn again.
"""

import io
import textwrap

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.image import imsave
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.text import Text
from matplotlib.ticker import ScalarFormatter
from matplotlib.transforms import blended_transform_factory

from ins_sim.constants import KM_M, MINUTE_S

MAX_POINTS = 4000
"""Points per plotted line at most (min/max pairs)."""
MINUTES_AFTER_S = 20 * MINUTE_S
"""Time axes read in minutes for runs longer than this, in seconds otherwise."""
DPI = 100
PHASE_COLOURS = tuple(colormaps["Set3"].colors) + tuple(colormaps["Pastel1"].colors[:-1])
"""Background colours of the phases, all distinct (ColorBrewer's Set3 and Pastel1): a run
of more phases than this repeats them, numbered apart."""
PHASE_ALPHA = 0.28
STRIP = (1.0, 1.055)
"""Bottom and top of the phase strip above a time axes, in axes fractions."""
NUMBER_MIN_FRACTION = 0.012
"""A phase's number is written in the strip when it spans at least this fraction of the axis."""
MIN_TEXT_PT = 4.0
"""Smallest font fit_text shrinks a text to (pt; legible when the PNG is zoomed)."""
TEXT_SHRINK = 0.93
"""Factor by which fit_text shrinks a font at each try."""
TICK_POWER_LIMITS = (-2, 5)
"""Tick labels outside 1e-2..1e5 take a common power of ten, so that they stay short."""
LIFTOFF_STYLE = {"color": "tab:blue", "linestyle": ":", "linewidth": 1.1}
CROP_IN = {"left": 0.85, "right": 0.12, "bottom": 0.6, "top": 0.62}
"""Room around an Axes cut out of a figure for the page, inches: tick labels and axis label
on the left and below, title and phase strip above."""
UNITS = {
    "length": (("km", 1.0 / KM_M, 1e4), ("m", 1.0, 0.1), ("cm", 100.0, 1e-3), ("mm", 1e3, 0.0)),
    "speed": (("m/s", 1.0, 1.0), ("cm/s", 100.0, 0.01), ("mm/s", 1e3, 0.0)),
    "angle": (("arcmin", 1.0, 0.0),),
}
"""Display units of errors held in m, m/s and arcmin: (unit, factor, from this magnitude on,
in the held unit). The first whose threshold the largest magnitude reaches is used, so that
tick labels read 1.5 cm/s rather than 0.015 with an offset. Angle errors are in arcmin in
every plot, as in every table."""


def envelope(x, y, max_points=MAX_POINTS):
    """(x, y) decimated to at most about ``max_points`` points: in each of max_points / 2
    equal buckets the samples of least and greatest y, in time order, and the last sample."""
    x = np.asarray(x)
    y = np.asarray(y)
    n = len(y)
    if n <= max_points:
        return x, y
    size = -(-n // (max_points // 2))
    buckets = -(-n // size)
    padded = np.full(buckets * size, y[-1], dtype=np.float64)
    padded[:n] = y
    blocks = np.where(np.isnan(padded), 0.0, padded).reshape(buckets, size)
    start = np.arange(buckets) * size
    pair = np.sort(
        np.stack([start + blocks.argmin(axis=1), start + blocks.argmax(axis=1)], axis=1), axis=1
    )
    index = np.minimum(np.append(pair.ravel(), n - 1), n - 1)
    return x[index], y[index]


def stride_index(n, max_points=MAX_POINTS):
    """Indices of every k-th of n samples and the last, at most about ``max_points``."""
    if n <= max_points:
        return np.arange(n)
    return np.append(np.arange(0, n, -(-n // max_points)), n - 1)


def stride(x, y, max_points=MAX_POINTS):
    """(x, y) thinned to every k-th sample and the last, at most about ``max_points``: for
    curves in the plane (the ground track), where min/max buckets of one coordinate would
    distort the other."""
    index = stride_index(len(y), max_points)
    return np.asarray(x)[index], np.asarray(y)[index]


def time_scale(nav_time_s):
    """(factor, axis label) of a time axis for navigation times ``nav_time_s``."""
    if len(nav_time_s) and nav_time_s[-1] > MINUTES_AFTER_S:
        return 1.0 / MINUTE_S, "navigation time, min"
    return 1.0, "navigation time, s"


def display_unit(kind, values):
    """(unit, factor) to show ``values`` (m, m/s or arcmin, by ``kind`` of UNITS) in: the
    largest unit whose threshold their largest finite magnitude reaches."""
    finite = np.abs(np.asarray(values, dtype=float))
    finite = finite[np.isfinite(finite)]
    peak = float(finite.max()) if finite.size else 0.0
    for unit, factor, low in UNITS[kind]:
        if peak >= low:
            return unit, factor
    return UNITS[kind][-1][:2]


def phases(truth_rows, nav_time_s):
    """Contiguous flight phases [(name, start, end)] in navigation time (s), from the truth's
    optional ``phase`` column; [] without one. Rows without a name are left unshaded."""
    if "phase" not in truth_rows.columns or len(truth_rows) == 0:
        return []
    column = truth_rows["phase"].astype("category")
    codes = column.cat.codes.to_numpy()
    labels = [str(c) for c in column.cat.categories]
    change = np.flatnonzero(codes[1:] != codes[:-1]) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(codes) - 1]])
    return [
        (labels[codes[a]], float(nav_time_s[a]), float(nav_time_s[b]))
        for a, b in zip(starts, ends)
        if codes[a] >= 0 and labels[codes[a]]
    ]


def phase_colours(spans):
    """{name: colour} of the phases in order of first appearance."""
    colours = {}
    for name, _, _ in spans:
        colours.setdefault(name, PHASE_COLOURS[len(colours) % len(PHASE_COLOURS)])
    return colours


def phase_numbers(spans):
    """{name: number from 1} of the phases in order of first appearance."""
    return {name: k + 1 for k, name in enumerate(phase_colours(spans))}


def shade_phases(ax, spans, factor):
    """Shade the phases on a time axis and draw a strip just above it holding each phase's
    number (phase_legend_handles names them), so that a short phase keeps its label. The
    bands of a panel are two collections (inside the axes and in the strip), not a patch
    each, which keeps a many-phase run quick to draw."""
    if not spans:
        return
    colours, numbers = phase_colours(spans), phase_numbers(spans)
    width = (spans[-1][2] - spans[0][1]) or 1.0
    strip = blended_transform_factory(ax.transData, ax.transAxes)
    faces = [colours[name] for name, _, _ in spans]
    for (low, high), alpha, clip in (((0.0, 1.0), PHASE_ALPHA, True), (STRIP, 1.0, False)):
        boxes = [
            [(a * factor, low), (b * factor, low), (b * factor, high), (a * factor, high)]
            for _, a, b in spans
        ]
        ax.add_collection(
            PolyCollection(
                boxes,
                facecolors=faces,
                alpha=alpha,
                linewidths=0,
                zorder=0,
                transform=strip,
                clip_on=clip,
            ),
            autolim=False,
        )
    for name, start, end in spans:
        if (end - start) / width >= NUMBER_MIN_FRACTION:
            ax.text(
                (start + end) / 2 * factor,
                sum(STRIP) / 2,
                str(numbers[name]),
                transform=strip,
                ha="center",
                va="center",
                fontsize=7,
                clip_on=False,
            )


def phase_legend_handles(spans, liftoff_s=None, factor=1.0, unit="s"):
    """Legend handles naming the numbered phases (and the lift-off line)."""
    colours, numbers = phase_colours(spans), phase_numbers(spans)
    handles = [Patch(color=colours[n], label=f"{numbers[n]} {n}") for n in numbers]
    if liftoff_s is not None:
        handles.append(
            Line2D([], [], label=f"lift-off, {liftoff_s * factor:.4g} {unit}", **LIFTOFF_STYLE)
        )
    return handles


def mark_liftoff(ax, liftoff_s, factor):
    """A dotted vertical line at the lift-off on a time axis (navigation time, s)."""
    if liftoff_s is not None:
        ax.axvline(liftoff_s * factor, zorder=1, **LIFTOFF_STYLE)


def liftoff_nav_s(settings, truth_rows, nav_time_s):
    """Lift-off in navigation time (s): run.json's ``liftoff.t_s``, else the first sample
    off the wheels (truth's ``wow`` 0 after 1); None when it is not within the rows."""
    t_s = truth_rows["t_s"].to_numpy() if len(truth_rows) else np.zeros(0)
    if not len(t_s):
        return None
    offset = float(t_s[0] - nav_time_s[0])
    liftoff = (settings or {}).get("liftoff")
    if isinstance(liftoff, dict) and isinstance(liftoff.get("t_s"), int | float):
        at = float(liftoff["t_s"]) - offset
    elif "wow" in truth_rows.columns:
        wow = truth_rows["wow"].to_numpy()
        off = np.flatnonzero((wow[1:] == 0) & (wow[:-1] == 1)) + 1
        if not off.size:
            return None
        at = float(nav_time_s[off[0]])
    else:
        return None
    return at if nav_time_s[0] <= at <= nav_time_s[-1] else None


def plain(ax):
    """Tick labels without an offset, a power of ten only outside TICK_POWER_LIMITS; a grid."""
    for axis in (ax.xaxis, ax.yaxis):
        formatter = ScalarFormatter(useOffset=False)
        formatter.set_powerlimits(TICK_POWER_LIMITS)
        axis.set_major_formatter(formatter)
    ax.grid(True, linewidth=0.4, alpha=0.6)


def fit_text(fig, artist, lines, width_chars, min_pt=MIN_TEXT_PT):
    """Set the Text ``artist`` to ``lines`` wrapped at ``width_chars`` characters (the
    continuation of a line indented), shrinking its font, and widening the wrap with it, until
    its box lies inside the Figure ``fig`` (no line cut off whatever its length), down to
    ``min_pt``; returns the size (pt)."""
    renderer = fig.canvas.get_renderer()
    start_pt = size = artist.get_fontsize()
    while True:
        width = int(width_chars * start_pt / size)
        artist.set_text(
            "\n".join(
                part or ""
                for line in lines
                for part in (textwrap.wrap(line, width, subsequent_indent="  ") or [""])
            )
        )
        artist.set_fontsize(size)
        box = artist.get_window_extent(renderer)
        inside = box.x0 >= 0.0 and box.y0 >= 0.0 and box.x1 <= fig.bbox.x1 and box.y1 <= fig.bbox.y1
        if inside or size <= min_pt:
            return size
        size = max(min_pt, size * TEXT_SHRINK)


def new_figure(size_in, margins):
    """A Figure on its own Agg canvas, with fixed margins (a layout engine would cost a second
    drawing pass)."""
    fig = Figure(figsize=size_in, dpi=DPI)
    fig.subplots_adjust(**margins)
    FigureCanvasAgg(fig)
    return fig


def _png(rgb):
    buffer = io.BytesIO()
    imsave(buffer, rgb, format="png", metadata={"Software": None})
    return buffer.getvalue()


def plain_text(fig):
    """Make every text of ``fig`` that holds a dollar sign (a result's name, a scenario's
    title, a student's name) plain text: matplotlib would read what lies between two ``$`` as
    mathtext, and refuse or render it. The package writes no mathtext of its own; tick labels
    made at drawing time (a log axis's powers of ten) are not touched."""
    for text in fig.findobj(Text):
        if "$" in text.get_text():
            text.set_parse_math(False)


def png_bytes(fig, dpi=None):
    """The Figure as PNG bytes at ``dpi`` (default: the figure's own); no timestamp or software
    tag, so that the same figure gives the same bytes; its texts plain (plain_text)."""
    plain_text(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, metadata={"Software": None})
    return buffer.getvalue()


def panel_pngs(fig, panels):
    """(PNG of the whole Figure, {name: PNG of one panel}) from a single drawing; ``panels``
    maps names to Axes, each cut out with CROP_IN of room around it for its labels, title and
    phase strip (the layout is fixed, so that the room is known without measuring text), but
    not reaching up into a figure legend above it. Texts are plain (plain_text)."""
    plain_text(fig)
    fig.canvas.draw()
    rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3]
    height, width = rgb.shape[:2]
    renderer = fig.canvas.get_renderer()
    legend_bottoms = [legend.get_window_extent(renderer).y0 for legend in fig.legends]
    cuts = {}
    for name, ax in panels.items():
        box = ax.get_position()
        x0 = max(int((box.x0 * fig.get_figwidth() - CROP_IN["left"]) * fig.dpi), 0)
        x1 = min(int((box.x1 * fig.get_figwidth() + CROP_IN["right"]) * fig.dpi), width)
        axes_top = box.y1 * fig.get_figheight() * fig.dpi
        top = min(
            [axes_top + CROP_IN["top"] * fig.dpi] + [y for y in legend_bottoms if y > axes_top]
        )
        bottom = (box.y0 * fig.get_figheight() - CROP_IN["bottom"]) * fig.dpi
        rows = slice(max(height - int(top), 0), min(height - int(bottom), height))
        cuts[name] = _png(rgb[rows, x0:x1])
    return _png(rgb), cuts
