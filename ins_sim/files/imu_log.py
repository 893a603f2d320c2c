"""The practicum's IMU log (manual section 4.2; docs/formats.md).

A text file: a header line, then one tab-separated line per sample
``t  w_z1 w_z2 w_z3  f_z1 f_z2 f_z3`` with t in s, the absolute angular rate w_z in deg/s and
the specific force f_z in m/s^2, both in instrument axes. Sample i holds the mean rate and
mean specific force over [t_i, t_{i+1}]. Read with any whitespace.
"""

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.constants import IMU_RATE_HZ, STANDARD_GRAVITY_MPS2
from ins_sim.exceptions import InputError
from ins_sim.files import atomic
from ins_sim.files.bounded import (
    BOM,
    check_lines,
    check_number,
    fields_of,
    give_back_memory,
    is_number,
    line_of_row,
)
from ins_sim.files.fixed_point import format_table

HEADER = "t_s\tomega_z1_dps\tomega_z2_dps\tomega_z3_dps\tf_z1_mps2\tf_z2_mps2\tf_z3_mps2"
DECIMALS = (4, 12, 12, 12, 9, 9, 9)
"""Three digits more than the manual's example (9 and 6). The manual's precision already
rounds by at most 5e-10 deg/s (1.8e-6 deg/h) and 5e-7 m/s^2; the extra digits keep an ideal
log a faithful copy of the flight model's motion, so that the tests and studies that compare
the navigator with closed forms at the millimetre level measure the navigator and not the
file (in a stationary log the rounding is not noise but a constant bias)."""
SIGNED = (False, True, True, True, True, True, True)
N_COLUMNS = 7
INTERVAL_TOLERANCE = 0.05
"""A sample interval may differ from the nominal 1/rate by this fraction at most."""
MAX_RATE_DPS = 2000.0
"""Largest rate an IMU reads on an axis: the widest range of MEMS gyros (+-2000 deg/s)."""
MAX_SPECIFIC_FORCE_MPS2 = 50.0 * STANDARD_GRAVITY_MPS2
"""Largest specific force an IMU reads on an axis: 50 g, beyond tactical accelerometers'
ranges and far beyond any aircraft."""


@dataclass(frozen=True)
class ImuLog:
    """An IMU log: t_s (n,), omega_dps (n, 3) and f_mps2 (n, 3) in instrument axes."""

    t_s: np.ndarray
    omega_dps: np.ndarray
    f_mps2: np.ndarray

    def __len__(self):
        return len(self.t_s)


def format_log(log):
    """The log as the practicum's text, bytes."""
    table = np.column_stack([log.t_s, log.omega_dps, log.f_mps2])
    return (HEADER + "\n").encode() + format_table(table, DECIMALS, SIGNED, sep="\t")


def as_written(log):
    """The log as it reads back from its file: every value rounded as format_log writes it,
    so that what is computed from it equals what is computed from the file."""
    table = pd.read_csv(
        io.BytesIO(format_log(log)), sep="\t", dtype=np.float64, engine="c"
    ).to_numpy()
    return ImuLog(
        t_s=table[:, 0].copy(), omega_dps=table[:, 1:4].copy(), f_mps2=table[:, 4:7].copy()
    )


def write_log(path, log):
    """Write a log in the practicum's format, atomically.

    Parameters
    ----------
    path : str or Path
        The file to write (replaced whole, through a temporary file in its folder).
    log : ImuLog
        n samples: t_s (n,) in s, omega_dps (n, 3) in deg/s, f_mps2 (n, 3) in m/s^2.
    """
    atomic.write_bytes(path, format_log(log))


def _lines(path, start=1):
    """(line number, text) of the lines of a file from line ``start`` on, streamed; a line that
    is not UTF-8 is an InputError naming it. A leading byte-order mark is dropped."""
    with open(path, "rb") as f:
        for number, raw in enumerate(f, start=1):
            if number == 1 and raw.startswith(BOM):
                raw = raw[len(BOM) :]
            if number < start:
                continue
            try:
                yield number, raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                raise InputError(f"{path}:{number}", f"not UTF-8 text ({exc.reason})") from None


def _header_lines(path):
    """1 if the first line is a header (not seven numbers), else 0."""
    for _, line in _lines(path):
        fields = fields_of(line)
        return 0 if fields and all(is_number(x) for x in fields) else 1
    return 0


def _find_bad_line(path, first_data):
    """Raise the InputError of the first malformed data line (the slow, careful pass)."""
    for number, line in _lines(path, first_data + 1):
        fields = fields_of(line)
        if not fields:
            continue
        where = f"{path}:{number}"
        if len(fields) != N_COLUMNS:
            raise InputError(
                where,
                f"expected {N_COLUMNS} columns (t, 3 rates in deg/s, 3 specific forces in "
                f"m/s^2) separated by blanks or tabs, found {len(fields)}",
            )
        for k, field in enumerate(fields, start=1):
            check_number(field, where, k)


def _line_of(path, first_data, sample):
    """file:line of data sample ``sample`` (blank lines are not samples)."""
    return line_of_row(path, sample, first_data + 1)


def _parse(path, first_data):
    """The (n, 7) table by pandas' C parser, or None where it fails (then the careful pass
    names the line)."""
    try:
        frame = pd.read_csv(
            path,
            sep=r"\s+",
            header=None,
            skiprows=first_data,
            dtype=np.float64,
            engine="c",
            encoding="utf-8-sig",
        )
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
        return None
    return frame.to_numpy()


def beyond_range(omega_dps, f_mps2):
    """(sample index, problem) of the first rate or specific force (n, 3 arrays) beyond what an
    IMU reads (MAX_RATE_DPS, MAX_SPECIFIC_FORCE_MPS2), or None: the one rule read_log applies
    and the commands that write a log (corrupt) apply before writing."""
    for values, limit, what, unit in (
        (omega_dps, MAX_RATE_DPS, "rate", "deg/s"),
        (f_mps2, MAX_SPECIFIC_FORCE_MPS2, "specific force", "m/s^2"),
    ):
        beyond = ~(np.abs(values) <= limit)
        if beyond.any():
            k, axis = np.argwhere(beyond)[0]
            return int(k), (
                f"{what} {values[k, axis]:g} {unit} on axis z{axis + 1} is beyond what an IMU "
                f"reads (at most {limit:g} {unit})"
            )
    return None


def read_log(path, rate_hz=IMU_RATE_HZ):
    """Read and check a log in the practicum's format.

    Parameters
    ----------
    path : str or Path
        The log: an optional header line, then seven numeric columns per line (t in s, three
        rates in deg/s, three specific forces in m/s^2), separated by blanks or tabs.
    rate_hz : float
        The nominal sample rate; every interval must be within INTERVAL_TOLERANCE of 1/rate_hz.

    Returns
    -------
    ImuLog

    Raises
    ------
    InputError
        Naming the file and the line: a line longer than bounded.MAX_LINE_BYTES, a missing,
        non-numeric or non-finite column, a rate or specific force beyond what an IMU reads,
        a time that does not increase, an interval off the rate, or no samples at all.
    """
    path = Path(path)
    check_lines(path)
    first_data = _header_lines(path)
    table = _parse(path, first_data)
    if (
        table is None
        or table.ndim != 2
        or table.shape[1] != N_COLUMNS
        or not np.isfinite(table).all()
    ):
        _find_bad_line(path, first_data)
        if table is None or table.size == 0:
            raise InputError(path, "holds no samples")
        raise InputError(path, "could not be read as seven columns of numbers")
    beyond = beyond_range(table[:, 1:4], table[:, 4:7])
    if beyond is not None:
        raise InputError(_line_of(path, first_data, beyond[0]), beyond[1])
    t_s = table[:, 0]
    dt_s = np.diff(t_s)
    nominal_s = 1.0 / rate_hz
    if len(dt_s):
        bad = np.flatnonzero(dt_s <= 0.0)
        if len(bad):
            k = bad[0] + 1
            raise InputError(
                _line_of(path, first_data, k),
                f"time {t_s[k]:.4f} s does not increase (previous sample {t_s[k - 1]:.4f} s)",
            )
        bad = np.flatnonzero(np.abs(dt_s - nominal_s) > INTERVAL_TOLERANCE * nominal_s)
        if len(bad):
            k = bad[0] + 1
            raise InputError(
                _line_of(path, first_data, k),
                f"sample interval {dt_s[k - 1]:.4f} s, expected {nominal_s:.4f} s ({rate_hz:g} "
                f"Hz) within {INTERVAL_TOLERANCE:.0%}",
            )
    log = ImuLog(t_s=t_s.copy(), omega_dps=table[:, 1:4].copy(), f_mps2=table[:, 4:7].copy())
    del table
    give_back_memory()
    return log
