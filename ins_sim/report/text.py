"""Text the commands print: aligned text tables, the summary of errors against truth, and
what ``navigate`` says of a result."""

import math

import numpy as np

from ins_sim.constants import MINUTE_S
from ins_sim.nav.earth import position_errors_m
from ins_sim.scoring.nav_errors import SUMMARY_ROWS, drift_rates

MIN_DECIMALS = 3
"""Decimals of a table's numbers at least (mm in m, 0.001 arcmin)."""
SIGNIFICANT = 2
"""Significant digits the smallest nonzero number of a quantity keeps."""
MAX_DECIMALS = 6
"""Beyond this many decimals a quantity's numbers all print in exponent form."""


def text_table(header, rows, left_columns=1):
    """Aligned text lines of a table of strings: the first ``left_columns`` columns flush
    left, the rest flush right."""
    widths = [max(len(r[k]) for r in [header] + rows) for k in range(len(header))]
    return [
        "  ".join(
            c.ljust(w) if k < left_columns else c.rjust(w)
            for k, (c, w) in enumerate(zip(r, widths))
        )
        for r in [header] + rows
    ]


def _mark_label(mark_s):
    return f"{mark_s / MINUTE_S:g} min"


def formatter(values):
    """The one format of a quantity's numbers in a table (a row or a column of one unit):
    fixed-point with MIN_DECIMALS decimals, or as many as give its smallest nonzero magnitude
    SIGNIFICANT digits, up to MAX_DECIMALS; past that, every number in exponent form. Returns
    a function of one value (None: '-')."""
    small = min(
        (abs(v) for v in values if v is not None and v != 0.0 and math.isfinite(v)), default=None
    )
    decimals = MIN_DECIMALS
    if small is not None:
        decimals = max(MIN_DECIMALS, SIGNIFICANT - 1 - math.floor(math.log10(small)))
    spec = f".{decimals}f" if decimals <= MAX_DECIMALS else f".{SIGNIFICANT - 1}e"

    def show(value):
        return "-" if value is None else f"{value:{spec}}"

    return show


def display(value):
    """One number alone in its quantity: formatter([value])(value)."""
    return formatter([value])(value)


def table(summary):
    """The summary as a table of strings: (header, rows), display units m, m/s and arcmin, one
    number format a row (formatter)."""
    header = ["error", "unit", "end", "max |.|", "RMS"] + [
        _mark_label(m) for m in summary["marks_s"]
    ]

    rows = []
    for name, label, unit, factor in SUMMARY_ROWS:
        q = summary["errors"][name]
        values = [
            None if v is None else v * factor
            for v in [q["end"], q["max_abs"], q["rms"]] + list(q["at_marks"])
        ]
        show = formatter(values)
        rows.append([label, unit] + [show(v) for v in values])
    return header, rows


def drift_line(summary):
    """One line stating the horizontal drift rate and its definition."""
    kmph, nmiph = drift_rates(summary["drift_rate_mps"])
    if kmph is None:
        return "horizontal drift rate: undefined (no navigation time)"
    return (
        f"horizontal drift rate {kmph:.3f} km/h = {nmiph:.3f} nmi/h "
        f"(horizontal error at the end / {summary['nav_time_s']:g} s of navigation)"
    )


def format_summary(summary):
    """The summary as text lines, the table's columns aligned."""
    header, rows = table(summary)
    lines = [
        f"errors against truth (navigation minus truth) over {summary['nav_time_s']:g} s of "
        "navigation,",
        f"t = {summary['t_start_s']:.2f} s to {summary['t_end_s']:.2f} s, {summary['samples']} "
        "samples:",
    ]
    lines += text_table(header, rows, left_columns=2)
    lines.append(drift_line(summary))
    return lines


def navigation_lines(inp, result):
    """The short text ``navigate`` prints of a result (inputs.run.NavigateInput ``inp``,
    nav.navigator.Navigation ``result``): alignment (or the truth start), latitude estimate,
    final position."""
    a = result.alignment
    config = result.config
    frame = result.frame
    first, last = frame.iloc[0], frame.iloc[-1]
    lines = [
        f"navigated {inp.imu_path}: {len(frame)} samples from t = {first['t_s']:.2f} s to "
        f"{last['t_s']:.2f} s after {config.align_s:g} s of alignment; method "
        f"{config.method.label}, gravity {config.gravity.label}, vertical {config.vertical.label}",
    ]
    if a is None:
        lines.append(
            f"start from the truth at t = {first['t_s']:.2f} s (alignment skipped): psi "
            f"{first['psi_deg']:+.4f} deg, theta {first['theta_deg']:+.4f} deg, gamma "
            f"{first['gamma_deg']:+.4f} deg, speed "
            f"{np.linalg.norm(first[['v_east_mps', 'v_north_mps', 'v_up_mps']]):.2f} m/s"
        )
    else:
        lat_est_deg = float(np.degrees(a.lat_est_rad))
        lat_err_m = position_errors_m(
            inp.start.lat_deg,
            inp.start.lon_deg,
            inp.start.alt_m,
            lat_est_deg,
            inp.start.lon_deg,
            inp.start.alt_m,
        )[0]
        heading_deg = (-np.degrees(a.psi_rad)) % 360.0
        lines += [
            f"alignment: psi {np.degrees(a.psi_rad):+.4f} deg (aviation heading "
            f"{heading_deg:.4f} deg), theta {np.degrees(a.theta_rad):+.4f} deg, gamma "
            f"{np.degrees(a.gamma_rad):+.4f} deg",
            f"alignment's own latitude estimate, from the sensors alone (task 4.3; navigation uses "
            f"the given one): {lat_est_deg:.5f} deg, given {inp.start.lat_deg:.5f} deg (estimate "
            f"minus given {lat_est_deg - inp.start.lat_deg:+.5f} deg, {lat_err_m:+.1f} m)",
        ]
    lines.append(
        f"final position: lat {last['lat_deg']:.6f} deg, lon {last['lon_deg']:.6f} deg, alt "
        f"{last['alt_m']:.1f} m"
    )
    return lines
