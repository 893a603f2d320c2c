"""Fast fixed-point text formatting of numeric tables (the log and CSV writers' engine).

``format_table`` gives the bytes of ``'%.{d}f'`` (or ``'%+.{d}f'``) applied to every cell,
cells joined by a separator and rows ended by a newline, as printf would, but about ten
times faster: the integer part and the scaled fraction are turned into integers and their
digits written by a compiled loop.
Tables with non-finite values or cells too large for 64-bit integers fall back to printf.
"""

import math
from pathlib import Path

import numpy as np
from numba import njit

_INT_LIMIT = 9.0e18


_PAIRS = np.array([ord(str(k // 10)) * 256 + ord(str(k % 10)) for k in range(100)], np.int64)
"""The two ASCII digits of 0..99 (tens * 256 + units), so that digits are written in pairs."""


@njit(cache=True)
def _format(values, decimals, signed, sep, buf):
    n, m = values.shape
    pos = 0
    digits = np.empty(24, dtype=np.uint8)
    scales = np.empty(m)
    for j in range(m):
        scales[j] = 10.0 ** decimals[j]
    for i in range(n):
        for j in range(m):
            d = decimals[j]
            x = values[i, j]
            negative = math.copysign(1.0, x) < 0.0
            whole = math.floor(abs(x))
            scale = scales[j]
            frac = np.rint((abs(x) - whole) * scale)
            if frac >= scale:
                whole += 1.0
                frac -= scale
            q = np.int64(whole) * np.int64(scale) + np.int64(frac)
            nd = 0
            while q >= 100:
                pair = _PAIRS[q % 100]
                q //= 100
                digits[nd] = pair & 255
                digits[nd + 1] = pair >> 8
                nd += 2
            if q >= 10:
                pair = _PAIRS[q]
                digits[nd] = pair & 255
                digits[nd + 1] = pair >> 8
                nd += 2
            else:
                digits[nd] = 48 + q
                nd += 1
            while nd <= d:
                digits[nd] = 48
                nd += 1
            if negative:
                buf[pos] = 45
                pos += 1
            elif signed[j]:
                buf[pos] = 43
                pos += 1
            for k in range(nd - 1, -1, -1):
                buf[pos] = digits[k]
                pos += 1
                if k == d and d > 0:
                    buf[pos] = 46
                    pos += 1
            buf[pos] = sep if j < m - 1 else 10
            pos += 1
    return pos


def _printf(values, decimals, signed, sep):
    fmt = chr(sep).join(("%+." if s else "%.") + f"{d}f" for d, s in zip(decimals, signed))
    return (
        ("\n".join(fmt % row for row in map(tuple, values.tolist())) + "\n").encode()
        if len(values)
        else b""
    )


def format_table(values, decimals, signed=None, sep="\t"):
    """Bytes of the (n, m) float table ``values`` in fixed-point text.

    decimals: m ints, digits after the point per column; signed: m bools, True to print
    '+' before non-negative values ('%+.Nf'). Signs follow printf: a negative value that rounds
    to zero prints '-0.000'.
    """
    values = np.ascontiguousarray(values, dtype=np.float64).view()
    values.flags.writeable = False  # one compiled signature for read-only and writable tables
    decimals = np.asarray(decimals, dtype=np.int64)
    signed = (
        np.zeros(values.shape[1], dtype=np.bool_)
        if signed is None
        else np.asarray(signed, dtype=np.bool_)
    )
    sep_code = ord(sep)
    if values.size == 0:
        return b""
    largest = np.abs(values).max(axis=0)  # per column; NaN or inf if the column holds one
    if not np.isfinite(largest).all() or (largest * 10.0**decimals >= _INT_LIMIT).any():
        return _printf(values, decimals, signed, sep_code)
    width = int(np.max(np.log10(largest + 1.0) + decimals)) + 5
    buf = np.empty(values.shape[0] * values.shape[1] * width + 1, dtype=np.uint8)
    used = _format(values, decimals, signed, sep_code, buf)
    return buf[:used].tobytes()


def cache_filled():
    """Whether numba's cache already holds the compiled formatter, the kernel nearly every
    command runs: False on the first run of an installation or on a fresh NUMBA_CACHE_DIR,
    which compiles the kernels it uses."""
    return any(Path(_format._cache.cache_path).glob("fixed_point._format-*.nbi"))
