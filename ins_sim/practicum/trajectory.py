"""The trajectory a student hands in (docs/practicum.md, "The student's trajectory").

A text file with one row per sample time: t (s), latitude and longitude (deg), height above
the ellipsoid (m), and optionally V_E, V_N, V_U (m/s) and psi, theta, gamma (deg, the manual's
angles, psi counted toward West): 4 or 10 columns separated by blanks, tabs or commas. It may
start with a UTF-8 byte-order mark and one header line in any language and encoding (it is
not interpreted); lines may end in CRLF; blank lines are skipped. Every number is an ASCII
decimal (bounded.check_number): a decimal comma, a word, NaN or infinity is refused naming
the line and the column.

Reading is bounded as for every user's file: a regular file (files.intake), lines of at most
bounded.MAX_LINE_BYTES, files of at most MAX_BYTES. The data is read in blocks: a fast pass (a
scan of the bytes, then pandas' C parser) reads a well-formed block; a block it does not take
goes to the careful pass, line by line, which names the first bad line. Both give the same
numbers for every file the fast pass takes.

``match`` then puts the rows on the log's sample times and says clearly when the file looks
like radians, like metres East and North of the start, or like another flight.
"""

import array
import io
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.exceptions import InputError
from ins_sim.files.bounded import (
    BOM,
    check_lines,
    check_number,
    fields_of,
    is_number,
    line_of_row,
    open_error,
)
from ins_sim.files.intake import regular
from ins_sim.files.tables import NAV_COLUMNS, rows_at, time_keys
from ins_sim.nav.earth import position_errors_m

MAX_BYTES = 512 << 20
"""Largest trajectory file (512 MiB): five hours of 100 Hz rows of ten columns."""
SHORT_COLUMNS = NAV_COLUMNS[:4]
"""The four columns every trajectory has: t_s, lat_deg, lon_deg, alt_m."""
WIDTHS = (4, 10)
DATA_BYTES = np.zeros(256, dtype=bool)
DATA_BYTES[np.frombuffer(b"0123456789+-.eE, \t\r\n", dtype=np.uint8)] = True
"""The bytes a line of numbers may hold; a block with others goes to the careful pass."""
BLOCK_BYTES = 1 << 22
"""Data read and parsed at a time (4 MiB, about 90 000 rows): the careful pass reads at most
one block where pandas' parser stops."""
CAREFUL_BYTES = 1 << 16
"""Largest piece of a block the careful pass reads to name a bad line (about 1500 rows)."""
UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")
HEADER_SPLIT = re.compile(r"[\s,;]+")
DECIMAL_COMMA = re.compile(r"[+-]?[0-9]*,[0-9]+\Z")
HEADER_CHARS = 200
"""Characters of the header line kept for the grade (it is shown, never interpreted)."""
FAR_M = 10_000.0
"""A first row this far (horizontally) from the flight at its time is not a student's start:
every navigator, right or wrong, begins at the start point it was given."""
FAR_HEIGHT_M = 1_000.0
"""Likewise for the height of the first row."""
NEAR_M = 1_000.0
"""Read as radians, a first row this close to the flight is in radians (six decimals of a
radian are 6 m)."""
NEAR_ENU_M = 30.0
"""Read as metres East and North of the start, a first row this close to the flight's is in
those metres (at the start of navigation both are near zero: so near, to tell them from
small degrees)."""
CHECK_START_WITHIN_S = 60.0
"""The first row is checked against the flight only if it is this close to the start of
navigation (later, even a correct navigator's drift can exceed FAR_M)."""


@dataclass(frozen=True)
class Trajectory:
    """A student's trajectory: ``frame`` holds t_s, lat_deg, lon_deg, alt_m and, in a file of
    ten columns, v_east_mps, v_north_mps, v_up_mps, psi_deg, theta_deg, gamma_deg; ``header``
    is the header line as read (None without one); ``first_line`` the line of the first row."""

    path: Path
    frame: pd.DataFrame
    columns: int
    header: str | None
    first_line: int

    def line_of(self, row):
        """``file:line`` of data row ``row`` (blank lines are not rows)."""
        return line_of_row(self.path, row, self.first_line)


def _raw_lines(path):
    """(line number, bytes) of a file's lines, a leading byte-order mark dropped."""
    with open(path, "rb") as f:
        for number, raw in enumerate(f, start=1):
            yield number, raw[len(BOM) :] if number == 1 and raw.startswith(BOM) else raw


def _text(raw):
    """A line's bytes as text for splitting and messages: UTF-8, else the Cyrillic code page
    of Windows (cp1251) that a Russian editor may save in, undecodable bytes replaced."""
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return raw.decode("cp1251", errors="replace")


def _is_header(raw):
    """True if fewer than half the fields of a line (split at blanks, commas and semicolons)
    are numbers: a header, in any language."""
    fields = HEADER_SPLIT.split(_text(raw).strip())
    return sum(is_number(f) for f in fields) * 2 < len(fields)


def _start(path):
    """(header or None, line number of the first data line or None, byte offset of that
    line): the first non-blank line is the header if _is_header says so."""
    offset = len(BOM) if _has_bom(path) else 0
    header = None
    for number, raw in _raw_lines(path):
        if raw.strip():
            if header is not None or not _is_header(raw):
                return header, number, offset
            header = _text(raw).strip()[:HEADER_CHARS]
        offset += len(raw)
    return header, None, offset


def _has_bom(path):
    with open(path, "rb") as f:
        return f.read(len(BOM)) == BOM


def _blocks(path, offset):
    """The bytes of the file from byte ``offset`` on (the first data line) in
    blocks of about BLOCK_BYTES cut at line ends."""
    with open(path, "rb") as f:
        f.seek(offset)
        rest = b""
        while chunk := f.read(BLOCK_BYTES):
            data = rest + chunk
            cut = data.rfind(b"\n") + 1
            if cut == 0:
                rest = data
                continue
            yield data[:cut]
            rest = data[cut:]
        if rest:
            yield rest


def _parse_block(block, comma):
    """The (n, 4 or 10) table of a block of data lines by pandas' C parser, or None where the
    careful pass must look (a byte no number holds, a field pandas does not take, a value that
    is not finite, rows of other widths)."""
    if not DATA_BYTES[np.frombuffer(block, dtype=np.uint8)].all():
        return None
    try:
        frame = pd.read_csv(
            io.BytesIO(block),
            sep="," if comma else r"\s+",
            skipinitialspace=comma,
            header=None,
            dtype=np.float64,
            engine="c",
            encoding="latin-1",
        )
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
        return None
    table = frame.to_numpy()
    if table.ndim != 2 or table.shape[1] not in WIDTHS or not np.isfinite(table).all():
        return None
    return table


def _read_table(path, first_line, offset, capacity):
    """The (n, 4 or 10) table of the data lines from ``first_line`` (at byte ``offset``):
    block by block (_blocks) by pandas' C parser, and a block it does not take by the careful
    pass, line by line, which names the first bad line. When the file's last block holds a bad
    line (_last_block_is_bad, one block's work) the pass keeps no rows: a file of ten million
    rows with one bad last line is refused at pandas' pace with the memory of one block.
    ``capacity``: the file's number of lines, a bound of its rows."""
    with open(path, "rb") as f:
        f.seek(offset)
        comma = b"," in f.readline()
    if _last_block_is_bad(path, offset, comma):
        _scan(path, first_line, offset, comma, None)  # raises naming the first bad line
    return _scan(path, first_line, offset, comma, capacity)


def _last_block_is_bad(path, offset, comma):
    """True if the last BLOCK_BYTES of the data (from a line's start, at or after ``offset``)
    hold a line the careful pass refuses."""
    size = path.stat().st_size
    start = max(offset, size - BLOCK_BYTES)
    with open(path, "rb") as f:
        f.seek(start)
        data = f.read()
    if start > offset:
        data = data[data.find(b"\n") + 1 :]
    if not data.strip() or _parse_block(data, comma) is not None:
        return False
    try:
        _rows_of(path, data, 1, 1, None, comma)
    except InputError:
        return True
    return False


def _rows_of(path, block, line, first_line, width, comma):
    """The table of ``block`` (whole lines from line number ``line``; rows of ``width``
    columns, None: its first row's): by pandas' parser, or, where it does not take the block,
    by halves, so that the careful pass reads only a piece of at most CAREFUL_BYTES around the
    first bad line."""
    part = _parse_block(block, comma)
    if part is not None and (width is None or part.shape[1] == width):
        return part
    cut = block.rfind(b"\n", 0, len(block) // 2) + 1
    if len(block) <= CAREFUL_BYTES or cut == 0:
        numbered = enumerate(block.splitlines(keepends=True), start=line)
        return _careful_rows(path, numbered, first_line, width)
    head = _rows_of(path, block[:cut], line, first_line, width, comma)
    width = head.shape[1] if width is None and len(head) else width
    tail = _rows_of(path, block[cut:], line + block.count(b"\n", 0, cut), first_line, width, comma)
    parts = [p for p in (head, tail) if len(p)] or [head]
    return np.concatenate(parts)


def _scan(path, first_line, offset, comma, capacity):
    """The table of the data lines (_read_table), or with ``capacity`` None only their
    checks: InputError naming the first bad line, else an empty table."""
    table, n, width, line = None, 0, None, first_line
    for block in _blocks(path, offset):
        part = _rows_of(path, block, line, first_line, width, comma)
        line += block.count(b"\n")
        if not len(part):
            continue
        width = part.shape[1] if width is None else width
        if capacity is None:
            continue
        if table is None:
            table = np.empty((capacity, width))
        table[n : n + len(part)] = part
        n += len(part)
    return np.empty((0, WIDTHS[0])) if table is None else table[:n].copy()


def _width_problem(text, fields):
    """The message of a line whose fields are not 4 or 10 numbers."""
    blank_fields = fields_of(text)
    commas = [f for f in blank_fields if DECIMAL_COMMA.match(f)]
    if (
        len(blank_fields) in WIDTHS
        and commas
        and all(DECIMAL_COMMA.match(f) or is_number(f) for f in blank_fields)
    ):
        return (
            f"decimal commas ({commas[0]!r}): write numbers with a decimal point, "
            f"{commas[0].replace(',', '.')}"
        )
    if ";" in text:
        return "columns separated by ';': separate them by blanks, tabs or commas"
    return (
        f"expected {WIDTHS[0]} columns (t s, latitude deg, longitude deg, height m) or "
        f"{WIDTHS[1]} (then V_E, V_N, V_U m/s, psi, theta, gamma deg), found {len(fields)}"
    )


def _careful_rows(path, numbered, first_line, width=None):
    """The table of the (line number, bytes) lines ``numbered`` of ``path``, every field
    checked; the first row is at ``first_line`` and has ``width`` columns (None: this row's).
    InputError naming the first bad line. An (n, 4 or 10) array."""
    rows = array.array("d")
    for number, raw in numbered:
        if not raw.strip():
            continue
        where = f"{path}:{number}"
        text = _text(raw)
        fields = fields_of(text, commas=True)
        if not any(is_number(f) for f in HEADER_SPLIT.split(text.strip())):
            raise InputError(where, "holds no numbers: only the first line may be a header")
        if width is None and len(fields) not in WIDTHS:
            raise InputError(where, _width_problem(text, fields))
        if width is not None and len(fields) != width:
            if len(fields) not in WIDTHS:
                raise InputError(where, _width_problem(text, fields))
            raise InputError(
                where, f"{len(fields)} columns where the first row (line {first_line}) has {width}"
            )
        width = len(fields)
        for k, field in enumerate(fields, start=1):
            if not field:
                raise InputError(
                    where, f"column {k} is empty (two separators in a row, or one at the end)"
                )
        rows.extend(check_number(field, where, k) for k, field in enumerate(fields, start=1))
    width = width or WIDTHS[0]
    return np.frombuffer(rows, dtype=np.float64).reshape(len(rows) // width, width).copy()


def careful(path, first_line):
    """The table of a file, line by line from ``first_line``: every field checked, InputError
    naming the first bad line. Returns an (n, 4 or 10) array (n may be 0)."""
    numbered = ((n, raw) for n, raw in _raw_lines(path) if n >= first_line)
    return _careful_rows(path, numbered, first_line)


def read_trajectory(path, within=None):
    """Read a student's trajectory.

    Parameters
    ----------
    path : str or Path
        The file (module docstring: 4 or 10 columns, blanks, tabs or commas, an optional
        header line, CRLF, a byte-order mark).
    within : str, Path or None
        The folder the file was found in (a class's submissions): a link out of it is refused
        (files.intake.regular).

    Returns
    -------
    Trajectory
        Its rows in the order of the file, times strictly increasing.

    Raises
    ------
    InputError
        One line naming the file, and the line where there is one: not a regular file (a
        FIFO, a device, a link out of ``within``), a file too large, not text,
        a line too long, a field that is not an ASCII number, a row of another width, no rows,
        a time that does not increase.
    """
    path = regular(path, within)
    try:
        size = path.stat().st_size
        with open(path, "rb") as f:
            opening = f.read(2)
    except OSError as exc:
        raise open_error(path, exc) from None
    if size > MAX_BYTES:
        raise InputError(
            path, f"larger than {MAX_BYTES >> 20} MiB; a trajectory of a flight is far smaller"
        )
    if opening in UTF16_BOMS:
        raise InputError(path, "UTF-16 text: save the file as plain text (ASCII or UTF-8)")
    capacity = check_lines(path)
    header, first_line, offset = _start(path)
    if first_line is None:
        raise InputError(path, "holds no rows of numbers")
    table = _read_table(path, first_line, offset, capacity)
    if len(table) == 0:
        raise InputError(path, "holds no rows of numbers")
    columns = table.shape[1]
    frame = pd.DataFrame(table, columns=list(NAV_COLUMNS[:columns]))
    trajectory = Trajectory(path, frame, columns, header, first_line)
    steps = np.diff(table[:, 0])
    if (steps <= 0.0).any():
        k = int(np.flatnonzero(steps <= 0.0)[0]) + 1
        raise InputError(
            trajectory.line_of(k),
            f"time t = {table[k, 0]:.4f} s does not increase (previous row t = "
            f"{table[k - 1, 0]:.4f} s)",
        )
    return trajectory


def _time_hint(t_s, log_t_s):
    """Why a file's times may miss the log's: counted from zero or from another origin."""
    if abs(t_s[0]) < 1.0 and abs(log_t_s[0]) >= 1.0:
        return f"; it counts time from zero, the log from t = {log_t_s[0]:.2f} s: use the log's t"
    return ""


def match(trajectory, log_t_s, nav_start_s, truth, start):
    """The rows of a trajectory within navigation, after checking it belongs to this flight.

    Parameters
    ----------
    trajectory : Trajectory
    log_t_s : (n,) array
        The log's sample times, s, increasing.
    nav_start_s : float
        The first sample time of navigation (the end of the alignment), s.
    truth : DataFrame
        The flight's truth (tables.NAV_COLUMNS) at every sample time.
    start : nav.start.StartPoint
        The start point given to the student.

    Returns
    -------
    (DataFrame, int)
        The rows at t >= nav_start_s, with every column of tables.NAV_COLUMNS (NaN where the
        file has 4 columns), and the number of rows within the alignment left out.

    Raises
    ------
    InputError
        A row at a time that is not one of the log's sample times (its line); no row after
        the alignment; a first row that looks like radians, like metres East and North of
        the start, or like another flight.
    """
    frame = trajectory.frame
    t_s = frame["t_s"].to_numpy()
    log_t_s = np.asarray(log_t_s)
    keys = time_keys(t_s)
    log_keys = time_keys(log_t_s)
    at = np.clip(np.searchsorted(log_keys, keys), 0, len(log_keys) - 1)
    on_log = log_keys[at] == keys
    interval_s = float(np.median(np.diff(log_t_s))) if len(log_t_s) > 1 else 0.0
    span = f"t = {log_t_s[0]:.2f} to {log_t_s[-1]:.2f} s every {interval_s:.4g} s"
    if not on_log.any():
        raise InputError(
            trajectory.path,
            f"looks like another flight: its times t = {t_s[0]:.4f} to {t_s[-1]:.4f} s are not "
            f"sample times of this log ({span}){_time_hint(t_s, log_t_s)}",
        )
    if not on_log.all():
        k = int(np.flatnonzero(~on_log)[0])
        raise InputError(
            trajectory.line_of(k), f"t = {t_s[k]:.4f} s is not a sample time of the log ({span})"
        )
    inside = keys >= time_keys(nav_start_s)
    if not inside.any():
        raise InputError(
            trajectory.path,
            f"holds no row after the alignment: navigation starts at t = {nav_start_s:.2f} s, "
            f"the last row is at t = {t_s[-1]:.2f} s",
        )
    k0 = int(np.argmax(inside))
    rows = frame.iloc[k0:].reset_index(drop=True)
    if rows["t_s"].iloc[0] - nav_start_s <= CHECK_START_WITHIN_S:
        _check_first_row(trajectory, k0, truth, start)
    full = rows.reindex(columns=list(NAV_COLUMNS))
    return full, k0


def _check_first_row(trajectory, k, truth, start):
    """InputError if row ``k`` of the trajectory is not where the flight is at its time."""
    row = trajectory.frame.iloc[k]
    true = truth.iloc[int(rows_at(truth, [row["t_s"]], "truth", "truth", "the flight's")[0])]
    where = trajectory.line_of(k)

    def distance_m(lat_deg, lon_deg):
        north, east, _ = position_errors_m(
            true["lat_deg"], true["lon_deg"], true["alt_m"], lat_deg, lon_deg, true["alt_m"]
        )
        return float(np.hypot(north, east))

    a, b = float(row["lat_deg"]), float(row["lon_deg"])
    far_m = distance_m(a, b)
    if far_m > FAR_M:
        if distance_m(np.degrees(a), np.degrees(b)) < NEAR_M:
            raise InputError(
                where,
                f"looks like radians: latitude {a:g} and longitude {b:g} are "
                f"{np.degrees(a):.5f} and {np.degrees(b):.5f} deg; write them in degrees",
            )
        north, east, _ = position_errors_m(
            start.lat_deg, start.lon_deg, start.alt_m, true["lat_deg"], true["lon_deg"], 0.0
        )
        if min(np.hypot(a - east, b - north), np.hypot(a - north, b - east)) < NEAR_ENU_M:
            raise InputError(
                where,
                "looks like metres East and North of the start (ENU), not latitude and "
                "longitude in degrees",
            )
        raise InputError(
            where,
            f"looks like another flight: this row (t = {row['t_s']:.2f} s) is "
            f"{far_m / 1000.0:.1f} km from where this flight is at that time; a trajectory "
            "starts at the start point of start.txt",
        )
    dh_m = float(row["alt_m"] - true["alt_m"])
    if abs(dh_m) > FAR_HEIGHT_M:
        raise InputError(
            where,
            f"height {row['alt_m']:g} m is {dh_m:+.0f} m from this flight's at t = "
            f"{row['t_s']:.2f} s: is it in metres above the WGS-84 ellipsoid, from the start "
            "height of start.txt?",
        )
