"""The run's tables and settings: ``truth.csv``, ``nav.csv`` and ``run.json`` (docs/formats.md),
and matching their rows by sample time.

Both CSVs carry one row per IMU sample time and share NAV_COLUMNS: geodetic latitude and
longitude (deg), ellipsoidal height (m), Earth-relative velocity in geographic axes (m/s)
and the manual's angles psi (toward West), theta, gamma (deg). Truth may carry more columns.
Every such frame is built by ``nav_frame`` from these column names.
"""

import io
import json
from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.exceptions import InputError
from ins_sim.files import atomic, checks
from ins_sim.files.bounded import (
    NUMBER,
    check_lines,
    give_back_memory,
    line_of_row,
    open_error,
    read_settings_text,
)
from ins_sim.files.fixed_point import format_table
from ins_sim.files.intake import load_json

NAV_COLUMNS = (
    "t_s",
    "lat_deg",
    "lon_deg",
    "alt_m",
    "v_east_mps",
    "v_north_mps",
    "v_up_mps",
    "psi_deg",
    "theta_deg",
    "gamma_deg",
)
DECIMALS = {
    "t_s": 4,
    "lat_deg": 10,
    "lon_deg": 10,
    "alt_m": 4,
    "v_east_mps": 6,
    "v_north_mps": 6,
    "v_up_mps": 6,
    "psi_deg": 8,
    "theta_deg": 8,
    "gamma_deg": 8,
}
"""Digits after the point: 1e-10 deg of latitude is 11 micrometres; 1e-8 deg is 3.6e-5 arcsec."""
DEFAULT_DECIMALS = 6
TIME_KEY = 1e4
"""Times are compared as integers of 0.1 ms, the log's resolution (4 decimals)."""


def nav_frame(t_s, lat_deg, lon_deg, alt_m, v_enu_mps, angles_deg, **extra):
    """A DataFrame of NAV_COLUMNS (then the ``extra`` columns in order) from the sample times
    (n,), the position (n,) each, the velocity (n, 3) East, North, Up and the angles (n, 3)
    psi, theta, gamma."""
    v = np.asarray(v_enu_mps)
    angles = np.asarray(angles_deg)
    values = (
        t_s,
        lat_deg,
        lon_deg,
        alt_m,
        v[:, 0],
        v[:, 1],
        v[:, 2],
        angles[:, 0],
        angles[:, 1],
        angles[:, 2],
    )
    return pd.DataFrame({**dict(zip(NAV_COLUMNS, values)), **extra})


def time_keys(t_s):
    """Sample times as integers of 1/TIME_KEY s, for exact matching."""
    return np.rint(np.asarray(t_s, dtype=float) * TIME_KEY).astype(np.int64)


def match_times(truth, nav):
    """Rows of ``truth`` at the sample times of ``nav`` (both DataFrames with t_s); times are
    matched to 0.1 ms, the log's resolution. Returns (truth_rows, nav_rows) of equal length,
    numbered from 0. Where every navigation time is a truth time, in a run of consecutive
    truth rows (the usual case), no row is copied: the truth's rows are a slice."""
    keys_truth = time_keys(truth["t_s"])
    keys_nav = time_keys(nav["t_s"])
    first = int(np.searchsorted(keys_truth, keys_nav[0])) if len(keys_nav) else 0
    rows = slice(first, first + len(keys_nav))
    if len(keys_nav) and np.array_equal(keys_truth[rows], keys_nav):
        return _numbered(truth.iloc[rows]), _numbered(nav)
    _, i_truth, i_nav = np.intersect1d(keys_truth, keys_nav, return_indices=True)
    return truth.iloc[i_truth].reset_index(drop=True), nav.iloc[i_nav].reset_index(drop=True)


def _numbered(frame):
    """``frame`` with its rows numbered from 0, its data not copied."""
    if isinstance(frame.index, pd.RangeIndex) and frame.index.start == 0 and frame.index.step == 1:
        return frame
    view = frame.iloc[:]
    view.index = pd.RangeIndex(len(frame))
    return view


def rows_at(table, t_s, where, kind, why):
    """Positions (n,) of the rows of ``table`` (a DataFrame with t_s) at each of the times t_s,
    matched to 0.1 ms; InputError naming ``where`` and the first time it lacks ("no KIND row
    at t = ... s (WHY)")."""
    keys = time_keys(table["t_s"].to_numpy())
    wanted = time_keys(t_s)
    order = np.argsort(keys, kind="stable")
    pos = np.clip(np.searchsorted(keys[order], wanted), 0, len(order) - 1)
    found = keys[order][pos] == wanted
    if not found.all():
        k = int(np.flatnonzero(~found)[0])
        raise InputError(where, f"no {kind} row at t = {np.asarray(t_s)[k]:.4f} s ({why})")
    return order[pos]


CHUNK_ROWS = 1 << 16
"""Rows formatted at a time: a table of any length is written with bounded extra memory."""


def csv_chunks(frame, decimals=None, rows=CHUNK_ROWS):
    """The bytes of a DataFrame as CSV, in chunks of ``rows`` rows (the header first):
    numeric columns in fixed point, text columns as they are, after the numeric ones.

    decimals: column name -> digits after the point, over DECIMALS and DEFAULT_DECIMALS;
    integer and boolean columns print without decimals.
    """
    digits = {**DECIMALS, **(decimals or {})}
    names = list(frame.columns)

    def numeric(n):
        return pd.api.types.is_numeric_dtype(frame[n]) or pd.api.types.is_bool_dtype(frame[n])

    numbers = [n for n in names if numeric(n)]
    texts = [n for n in names if n not in numbers]
    if not numbers:
        raise ValueError("a table needs at least one numeric column")
    places = [
        0
        if pd.api.types.is_integer_dtype(frame[n]) or pd.api.types.is_bool_dtype(frame[n])
        else digits.get(n, DEFAULT_DECIMALS)
        for n in numbers
    ]
    yield (",".join(numbers + texts) + "\n").encode()
    for start in range(0, len(frame), rows):
        part = frame.iloc[start : start + rows]
        body = format_table(part[numbers].to_numpy(dtype=np.float64), places, sep=",")
        if texts:
            extra = part[texts[0]].astype(str)
            for name in texts[1:]:
                extra = extra + "," + part[name].astype(str)
            lines = body.decode().split("\n")[:-1]
            body = ("\n".join(map(",".join, zip(lines, extra.tolist()))) + "\n").encode()
        yield body


def format_csv(frame, decimals=None):
    """The bytes of a DataFrame as CSV, whole (csv_chunks joined)."""
    return b"".join(csv_chunks(frame, decimals))


def as_written(frame, decimals=None):
    """The table as it reads back from its CSV (format_csv, then pandas' reader as read_csv
    calls it), so that what is computed from it equals what is computed from the file."""
    return pd.read_csv(
        io.BytesIO(format_csv(frame, decimals)), encoding="utf-8-sig", dtype={"phase": "category"}
    )


def write_csv(path, frame, decimals=None):
    """Write a DataFrame as CSV atomically, formatted chunk by chunk (see csv_chunks)."""
    atomic.write_files({path: csv_chunks(frame, decimals)})


PLAUSIBLE = {
    "t_s": (-1e8, 1e8),
    "lat_deg": (-90.0, 90.0),
    "lon_deg": (-180.0, 360.0),
    "alt_m": (-1e4, 1e6),
    "v_east_mps": (-1e4, 1e4),
    "v_north_mps": (-1e4, 1e4),
    "v_up_mps": (-1e4, 1e4),
    "psi_deg": (-180.0, 180.0),
    "theta_deg": (-90.0, 90.0),
    "gamma_deg": (-180.0, 180.0),
}
"""Ranges of NAV_COLUMNS a trajectory can hold: the Earth's angles, heights from below the
Dead Sea's floor to 1000 km, speeds under 10 km/s."""


def line_of_data_row(path, row):
    """file:line of data row ``row`` of a CSV with one header line (blank lines skipped)."""
    return line_of_row(path, row, 2)


def read_header(path):
    """The column names of a CSV file's header line; InputError naming the file if it cannot
    be read as CSV."""
    path = Path(path)
    check_lines(path)
    try:
        return list(pd.read_csv(path, nrows=0, encoding="utf-8-sig").columns)
    except OSError as exc:
        raise open_error(path, exc) from None
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, f"not a readable CSV table ({exc})") from None


def read_csv(path, required=NAV_COLUMNS, extra=None):
    """Read a truth or navigation CSV (docs/formats.md) and check it.

    ``required`` columns must be there, numeric, finite and within PLAUSIBLE, with t_s
    increasing; of the other columns only ``extra`` ones are kept (all of them if None),
    text columns as categories. InputError naming the file, and the line where there is one.
    """
    path = Path(path)
    check_lines(path)
    try:
        header = pd.read_csv(path, nrows=0, encoding="utf-8-sig").columns
        keep = list(header) if extra is None else [c for c in header if c in required or c in extra]
        frame = pd.read_csv(path, usecols=keep, encoding="utf-8-sig", dtype={"phase": "category"})
    except OSError as exc:
        raise open_error(path, exc) from None
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, f"not a readable CSV table ({exc})") from None
    missing = [c for c in required if c not in frame.columns]
    if missing:
        raise InputError(
            path, f"missing column(s) {', '.join(missing)}; expected {', '.join(required)}"
        )
    if len(frame) == 0:
        raise InputError(path, "holds no rows")
    for c in required:
        column = frame[c]
        if not pd.api.types.is_numeric_dtype(column):
            values = pd.to_numeric(column.astype(str), errors="coerce")
            row = int(np.flatnonzero(values.isna().to_numpy())[0])
            raise InputError(
                line_of_data_row(path, row),
                f"column {c} is not a number: {checks.shown(column.iloc[row])}",
            )
        values = column.to_numpy(dtype=np.float64)
        low, high = PLAUSIBLE.get(c, (-np.inf, np.inf))
        bad = ~(np.isfinite(values) & (values >= low) & (values <= high))
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            found = "missing" if np.isnan(values[row]) else f"{values[row]:g}"
            raise InputError(
                line_of_data_row(path, row),
                f"column {c} is {found}; expected a finite number in [{low:g}, {high:g}]",
            )
    if "t_s" in required:
        steps = np.diff(frame["t_s"].to_numpy(dtype=np.float64))
        if (steps <= 0.0).any():
            row = int(np.flatnonzero(steps <= 0.0)[0]) + 1
            raise InputError(line_of_data_row(path, row), "time t_s does not increase")
    give_back_memory()
    return frame


FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
"""What makes a spreadsheet take a cell for a formula (OWASP, "CSV Injection")."""
NEUTRALISER = "'"


def spreadsheet_cell(value):
    """The text of a CSV cell that a spreadsheet shows as text: a cell beginning with one of
    FORMULA_STARTS gets a leading single quote (OWASP's rule), and so does one beginning with a
    quote, so that from_spreadsheet_cell undoes it exactly. A number, or a text that is one
    (``-1.5``, bounded.NUMBER), stays as it is: it can only be a number."""
    text = str(value)
    if NUMBER.match(text) or not text.startswith((*FORMULA_STARTS, NEUTRALISER)):
        return text
    return NEUTRALISER + text


def from_spreadsheet_cell(text):
    """The value spreadsheet_cell wrote as ``text``."""
    return text[1:] if text.startswith(NEUTRALISER) else text


def json_bytes(settings):
    """A settings dict as indented UTF-8 JSON, strict (no NaN or infinity)."""
    return (json.dumps(settings, indent=2, ensure_ascii=False, allow_nan=False) + "\n").encode(
        "utf-8"
    )


def write_json(path, settings):
    """Write a settings dict as indented JSON, atomically."""
    atomic.write_bytes(path, json_bytes(settings))


def read_json(path):
    """Read ``run.json`` (or summary.json); InputError naming the file if it is larger than
    bounded.MAX_SETTINGS_BYTES, not strict JSON (intake.load_json: no NaN or Infinity, no key
    given twice, nesting and numbers within bounds) or not an object."""
    path = Path(path)
    settings = load_json(read_settings_text(path), path)
    if not isinstance(settings, dict):
        raise InputError(path, "expected a JSON object of run settings")
    return settings
