"""Reading a user's files within bounds, so that no file, however large or strange, can take
more than its share of time and memory, and every refusal names the file and the line.

* Text tables (the IMU log, truth.csv, nav.csv, a student's trajectory) hold a handful of
  numbers per line: a line longer than MAX_LINE_BYTES is refused before anything is parsed,
  while the file is scanned in chunks of SCAN_BYTES.
* Settings files (YAML, JSON) are read whole, at most MAX_SETTINGS_BYTES.
* Numbers are ASCII decimal floats (``-1.5``, ``+2e-3``, ``.5``); Python's float() would also
  take ``1_0``, non-ASCII digits and spaces that are not ASCII, so the careful pass that names
  a bad line uses NUMBER and splits fields on ASCII blanks (and commas where a format allows).
"""

import ctypes
import ctypes.util
import math
import re

import numpy as np

from ins_sim.exceptions import InputError
from ins_sim.files.intake import regular

MAX_LINE_BYTES = 512
"""Longest line of a text table: a log line is about 100 bytes, a truth line about 200."""
SCAN_BYTES = 1 << 24
"""Chunk of a file scanned at a time for its line lengths (16 MiB)."""
MAX_SETTINGS_BYTES = 1 << 20
"""Largest run.json, summary.json, scenario or aircraft file (1 MiB; they are a few kB)."""
BOM = b"\xef\xbb\xbf"
"""The UTF-8 byte-order mark some editors put first; it is not part of the first field."""
NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
NOT_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)\Z", re.IGNORECASE)
BLANKS = re.compile(r"[ \t]+")
BLANKS_OR_COMMA = re.compile(r"[ \t]*,[ \t]*|[ \t]+")


def line_of_row(path, row, first_line):
    """``file:line`` of data row ``row`` (0-based) of a file whose rows start at line
    ``first_line`` (1-based); blank lines are not rows, a leading byte-order mark is dropped.
    For messages about a file already read within bounds; the bare path if it has fewer rows."""
    k = -1
    with open(path, "rb") as f:
        for number, raw in enumerate(f, start=1):
            if number == 1 and raw.startswith(BOM):
                raw = raw[len(BOM) :]
            if number >= first_line and raw.strip():
                k += 1
                if k == row:
                    return f"{path}:{number}"
    return str(path)


def open_error(path, exc):
    """The InputError of a file that cannot be opened or read."""
    if isinstance(exc, FileNotFoundError):
        return InputError(path, "no such file")
    if isinstance(exc, IsADirectoryError):
        return InputError(path, "is a folder, not a file")
    if isinstance(exc, PermissionError):
        return InputError(path, "permission denied")
    return InputError(path, f"cannot be read ({exc.strerror or exc})")


def check_lines(path, max_line_bytes=MAX_LINE_BYTES):
    """Scan a text file for a line longer than ``max_line_bytes`` or a NUL byte; InputError
    naming the line; anything but a regular file is refused first (intake.regular). Returns
    the number of lines."""
    path = regular(path)
    line, since_newline = 1, 0
    try:
        with open(path, "rb") as f:
            while chunk := f.read(SCAN_BYTES):
                data = np.frombuffer(chunk, dtype=np.uint8)
                if (data == 0).any():
                    at = line + int(np.count_nonzero(data[: int(np.argmax(data == 0))] == 10))
                    raise InputError(f"{path}:{at}", "holds a NUL byte: not a text file")
                ends = np.flatnonzero(data == 10)
                gaps = np.diff(ends, prepend=-1) - 1
                if len(ends):
                    gaps[0] += since_newline
                    longest = int(np.argmax(gaps))
                    if gaps[longest] > max_line_bytes:
                        raise InputError(f"{path}:{line + longest}", too_long(max_line_bytes))
                    since_newline = len(data) - 1 - int(ends[-1])
                else:
                    since_newline += len(data)
                line += len(ends)
                if since_newline > max_line_bytes:
                    raise InputError(f"{path}:{line}", too_long(max_line_bytes))
    except OSError as exc:
        raise open_error(path, exc) from None
    return line - (since_newline == 0)


def too_long(max_line_bytes):
    """The message of a line over the bound."""
    return f"line longer than {max_line_bytes} bytes; a line of this file holds a few numbers"


def read_settings_text(path, max_bytes=MAX_SETTINGS_BYTES):
    """The text of a settings file (UTF-8, a leading BOM dropped), at most ``max_bytes``; a
    regular file only (intake.regular)."""
    path = regular(path)
    try:
        with open(path, "rb") as f:
            data = f.read(max_bytes + 1)
    except OSError as exc:
        raise open_error(path, exc) from None
    if len(data) > max_bytes:
        raise InputError(path, f"larger than {max_bytes} bytes; a settings file is a few kilobytes")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(path, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None


def fields_of(line, commas=False):
    """The fields of a line split on ASCII blanks (and commas if ``commas``)."""
    text = line.strip(" \t\r\n")
    return [] if not text else (BLANKS_OR_COMMA if commas else BLANKS).split(text)


def is_number(field):
    """True for an ASCII decimal number (finite or not: nan and inf are numbers that
    check_number refuses with their own message)."""
    return bool(NUMBER.match(field) or NOT_FINITE.match(field))


def check_number(field, where, column):
    """The float of an ASCII decimal ``field``; InputError naming ``where`` (file:line) and
    the column for anything else, non-finite values included (``1e999`` is a decimal whose
    float is infinite)."""
    shown = field if len(field) <= 40 else field[:37] + "..."
    if NOT_FINITE.match(field):
        raise InputError(where, f"column {column} is not finite: {shown!r}")
    if not NUMBER.match(field):
        raise InputError(where, f"column {column} is not a number: {shown!r}")
    value = float(field)
    if not math.isfinite(value):
        raise InputError(where, f"column {column} is beyond the floating-point numbers: {shown!r}")
    return value


def _libc_trim():
    """glibc's malloc_trim, or None where the C library has none."""
    name = ctypes.util.find_library("c")
    try:
        return ctypes.CDLL(name).malloc_trim if name else None
    except (OSError, AttributeError):
        return None


_TRIM = _libc_trim()


def give_back_memory():
    """Return to the system the memory a reader's parsing freed (glibc keeps freed heap pages
    otherwise: parsing a large table leaves about its own size resident). Does nothing where
    the C library cannot."""
    if _TRIM is not None:
        _TRIM(0)
