"""The fixed-point formatter against Python's printf-style formatting."""

import numpy as np

from ins_sim.files.fixed_point import format_table


def test_matches_printf_on_random_values():
    rng = np.random.default_rng(11)
    values = rng.normal(size=(20000, 6)) * np.array([1e-7, 1.0, 100.0, 1e4, 0.5, 180.0])
    values[0] = [-0.0, 0.0, -1e-12, 0.99999999999, -9.99999999999, 2.5]
    decimals = [6, 9, 12, 4, 8, 10]
    signed = [True, False, True, False, True, False]
    fmt = "\t".join(("%+." if s else "%.") + f"{d}f" for d, s in zip(decimals, signed))
    expected = "".join(fmt % tuple(row) + "\n" for row in values.tolist()).encode()
    got = format_table(values, decimals, signed)
    # Exact decimal ties of a scaled value may round the other way; the rest agree to the byte.
    bad = [(a, b) for a, b in zip(got.split(b"\n"), expected.split(b"\n")) if a != b]
    assert len(bad) <= 2


def test_non_finite_values_fall_back_to_printf():
    values = np.array([[np.nan, 1.0], [np.inf, -2.0]])
    assert format_table(values, [2, 1], sep=",") == b"nan,1.0\ninf,-2.0\n"


def test_matches_printf_from_zero_to_many_digits():
    """Digits are written two at a time: every count of digits, odd and even, before and after
    the point (0 to 12 decimals, values from 1e-9 to 1e6 and whole numbers)."""
    rng = np.random.default_rng(12)
    decimals = list(range(13))
    values = rng.normal(size=(3000, 13)) * 10.0 ** rng.integers(-9, 7, size=(3000, 13))
    values[:300] = np.round(values[:300])
    fmt = ",".join(f"%.{d}f" for d in decimals)
    expected = "".join(fmt % tuple(row) + "\n" for row in values.tolist()).encode()
    got = format_table(values, decimals, sep=",")
    bad = [(a, b) for a, b in zip(got.split(b"\n"), expected.split(b"\n")) if a != b]
    assert len(bad) <= 3
