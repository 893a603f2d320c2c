"""What a person hands in: every file the package reads from a user (an IMU log, a truth or
navigation table, a student's trajectory, a roster, criteria, a scenario, an aircraft,
run.json and the other settings files) is checked here before it is parsed.

* A regular file only. A named pipe (FIFO), a device or a socket is refused before it is
  opened (opening a FIFO waits for a writer forever; a device can be endless). A folder
  scanned for files (a class's submissions) is given as ``within``: a symbolic link that leads
  out of it (a classmate's file, a system file) is refused, naming where it leads.
* Settings (JSON and YAML) nested at most MAX_DEPTH levels, numbers of at most MAX_NUMBER_CHARS
  characters, and JSON's numbers finite (``1e999`` parses as infinity otherwise). Python's
  parsers recurse per level and take integers of thousands of digits slowly; the bounds keep
  every refusal one line. YAML's bounds are applied by files.yaml_keys.StrictLoader.
"""

import json
import re
import stat
from pathlib import Path

import numpy as np

from ins_sim.exceptions import InputError

MAX_DEPTH = 32
"""Deepest nesting of lists and mappings in a settings file (run.json has 4 levels)."""
MAX_NUMBER_CHARS = 40
"""Longest number in a settings file: a float's repr has at most 24 characters, a seed of 64
bits 20 digits."""
KINDS = (
    (stat.S_ISDIR, "is a folder, not a file"),
    (stat.S_ISFIFO, "is a named pipe (FIFO), not a regular file"),
    (stat.S_ISCHR, "is a character device, not a regular file"),
    (stat.S_ISBLK, "is a block device, not a regular file"),
    (stat.S_ISSOCK, "is a socket, not a regular file"),
)
JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
OPENING, CLOSING = frozenset(b"[{"), frozenset(b"]}")


def regular(path, within=None):
    """``path`` (a Path) if it is a regular file, or a link to one; InputError saying what it
    is otherwise, without opening it. With the folder ``within``, a path whose real location
    lies outside that folder (through a symbolic link) is refused too."""
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        if path.is_symlink():
            raise InputError(path, "is a symbolic link to a file that does not exist") from None
        raise InputError(path, "no such file") from None
    except NotADirectoryError:
        raise InputError(path, "no such file (a part of the path is a file)") from None
    except PermissionError:
        raise InputError(path, "permission denied") from None
    except OSError as exc:
        raise InputError(path, f"cannot be read ({exc.strerror or exc})") from None
    for is_kind, problem in KINDS:
        if is_kind(mode):
            raise InputError(path, problem)
    if not stat.S_ISREG(mode):
        raise InputError(path, "is not a regular file")
    if within is not None:
        real, folder = path.resolve(), Path(within).resolve()
        if not real.is_relative_to(folder):
            raise InputError(
                path,
                f"is a symbolic link to {real}, outside {within}: hand in the file itself, "
                "not a link",
            )
    return path


def nesting_depth(text):
    """The deepest nesting of [ and { in JSON ``text``, strings left out."""
    codes = np.frombuffer(JSON_STRING.sub('""', text).encode("utf-8"), dtype=np.uint8)
    steps = np.isin(codes, list(OPENING)).astype(np.int32) - np.isin(codes, list(CLOSING))
    return int(np.cumsum(steps).max(initial=0))


def _no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    if len(set(keys)) < len(keys):
        twice = next(k for k in keys if keys.count(k) > 1)
        raise ValueError(f"key {twice!r} is given twice")
    return dict(pairs)


def _no_constant(name):
    raise ValueError(f"{name} is not a JSON number")


def _long(text):
    if len(text) > MAX_NUMBER_CHARS:
        raise ValueError(f"a number of {len(text)} characters (at most {MAX_NUMBER_CHARS})")


def _integer(text):
    _long(text)
    return int(text)


def _float(text):
    _long(text)
    value = float(text)
    if not np.isfinite(value):
        raise ValueError(f"{text} is beyond the floating-point numbers")
    return value


def load_json(text, path):
    """The value of strict JSON ``text`` read from ``path``: no NaN or Infinity, no key given
    twice, nesting and numbers within bounds, every number finite; InputError naming the file
    otherwise."""
    depth = nesting_depth(text)
    if depth > MAX_DEPTH:
        raise InputError(path, f"not valid JSON (nested {depth} levels deep; at most {MAX_DEPTH})")
    try:
        return json.loads(
            text,
            object_pairs_hook=_no_duplicates,
            parse_constant=_no_constant,
            parse_int=_integer,
            parse_float=_float,
        )
    except ValueError as exc:
        raise InputError(path, f"not valid JSON ({exc})") from None
