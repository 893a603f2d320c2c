"""The fuzz run of the trajectory reader, started by test_practicum_fuzz.py as a subprocess
whose address space and CPU time are limited (resource.setrlimit) before anything is
imported: every file hypothesis makes is either read (4 or 10 columns of finite numbers,
times increasing, the same numbers as the careful pass reads line by line) or refused with
InputError in one line naming the file (and the line); nothing else may happen.

    python tests/fuzz_trajectory.py ADDRESS_SPACE_BYTES CPU_SECONDS FOLDER EXAMPLES
"""

import resource
import sys

LIMIT_AS, LIMIT_CPU = int(sys.argv[1]), int(sys.argv[2])
resource.setrlimit(resource.RLIMIT_AS, (LIMIT_AS, LIMIT_AS))
resource.setrlimit(resource.RLIMIT_CPU, (LIMIT_CPU, LIMIT_CPU))

import re  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from ins_sim.exceptions import InputError  # noqa: E402
from ins_sim.practicum import trajectory  # noqa: E402

FOLDER = Path(sys.argv[3])
EXAMPLES = int(sys.argv[4])
PATH = FOLDER / "fuzz.txt"
WHERE = re.compile(re.escape(str(PATH)) + r"(:[0-9]+)?: \S")

tokens = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(-1e3, 1e3).map(lambda x: f"{x:.6f}"),
    st.integers(-(10**20), 10**20).map(str),
    st.sampled_from(["nan", "-inf", "1e", "1e+", "+", "-", ".", "..5", "1,5", "1_0", "0x1a"]),
    st.sampled_from(["+.5", "5.", "-0", "1E-3", "١٢", "１", "ш", "t", "lat", "\u00a0", ""]),
    st.sampled_from(["1e999", "-1e400", "1" * 400, "\x1b[2J", "\u202e", "\x00", "\u200c"]),
    st.text(max_size=6),
)
separators = st.sampled_from([" ", "\t", ",", ", ", " ,", ";", "  \t", "\u00a0", ""])
lines = st.builds(lambda ts, sep: sep.join(ts), st.lists(tokens, max_size=12), separators)
texts = st.builds(
    lambda bom, ls, newline, tail: bom + newline.join(ls) + tail,
    st.sampled_from(["", "\ufeff"]),
    st.lists(lines, max_size=25),
    st.sampled_from(["\n", "\r\n", "\r"]),
    st.sampled_from(["", "\n", "\r\n"]),
)
tables = st.builds(
    lambda n, width, sep, header, values, shuffle: (
        (header + "\n" if header else "")
        + "\n".join(
            sep.join(
                [f"{210.0 + 0.01 * (k if not shuffle else (k * 7) % n):.2f}"]
                + [repr(float(v)) for v in values[k % len(values)][: width - 1]]
            )
            for k in range(n)
        )
        + "\n"
    ),
    st.integers(1, 40),
    st.sampled_from([4, 10, 3, 5, 11]),
    st.sampled_from([" ", "\t", ",", ", "]),
    st.sampled_from(["", "t lat lon h", "время широта долгота высота", "1 2 3 4"]),
    st.lists(st.lists(st.floats(-1e6, 1e6), min_size=10, max_size=10), min_size=1, max_size=5),
    st.booleans(),
)
files = st.one_of(
    st.binary(max_size=3000),
    texts.map(lambda t: t.encode("utf-8")),
    texts.map(lambda t: t.encode("cp1251", errors="replace")),
    tables.map(lambda t: t.encode("utf-8")),
)


def check(data):
    """Read ``data`` as a trajectory file and check the outcome (module docstring)."""
    PATH.write_bytes(data)
    try:
        result = trajectory.read_trajectory(PATH)
    except InputError as exc:
        message = str(exc)
        assert "\n" not in message and "\r" not in message, message
        assert "\x1b" not in message and "\u202e" not in message, message
        assert WHERE.match(message), message
        return False
    table = result.frame.to_numpy()
    assert result.columns in (4, 10) and table.shape[1] == result.columns
    assert np.isfinite(table).all() and (np.diff(table[:, 0]) > 0.0).all()
    np.testing.assert_array_equal(trajectory.careful(PATH, result.first_line), table)
    return True


@settings(
    max_examples=EXAMPLES,
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(files)
def fuzz(data):
    check(data)


def large_files():
    """Files no generated example reaches: a 64 MiB line, and a valid table of 8 MB."""
    with open(PATH, "wb") as f:
        for _ in range(64):
            f.write(b"1" * (1 << 20))
    assert not _reads()
    rows = np.column_stack([210.0 + 0.01 * np.arange(200_000), np.ones((200_000, 3))])
    PATH.write_bytes(b"".join(b"%.2f 55.97 37.41 191.1\n" % t for t in rows[:, 0]))
    assert _reads()


def _reads():
    try:
        trajectory.read_trajectory(PATH)
    except InputError as exc:
        assert WHERE.match(str(exc)), str(exc)
        return False
    return True


if __name__ == "__main__":
    fuzz()
    large_files()
    print("ok")
