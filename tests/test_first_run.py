"""The first run on an empty numba cache says on a terminal, once, that it compiles: not on a
pipe (a script or a test reading stderr), and not once the cache holds the kernels."""

import os
import pty
import subprocess
import sys

import pytest

from ins_sim.cli import FIRST_RUN_NOTE


def stderr_of(argv, cache, terminal):
    """The stderr of ``python -m ins_sim ARGV`` with numba's cache in ``cache``, on a
    pseudo-terminal or on a pipe."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    command = [sys.executable, "-m", "ins_sim", *map(str, argv)]
    if not terminal:
        return subprocess.run(command, capture_output=True, text=True, env=env).stderr
    leader, follower = pty.openpty()
    try:
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=follower, env=env)
        os.close(follower)
        follower = None
        chunks = []
        while True:
            try:
                chunk = os.read(leader, 65536)
            except OSError:  # EIO: the terminal's other end is closed and all was read
                break
            if not chunk:
                break
            chunks.append(chunk)
        return b"".join(chunks).decode().replace("\r\n", "\n")
    finally:
        os.close(leader)
        if follower is not None:
            os.close(follower)


@pytest.mark.slow
def test_the_first_run_says_it_compiles_on_a_terminal_only(tmp_path):
    argv = ["navigate", tmp_path / "nosuch"]  # loads numba, then fails before compiling
    cache = tmp_path / "numba-cache"
    on_terminal = stderr_of(argv, cache, terminal=True)
    assert FIRST_RUN_NOTE in on_terminal and "no such run directory" in on_terminal
    on_pipe = stderr_of(argv, cache, terminal=False)
    assert FIRST_RUN_NOTE not in on_pipe and on_pipe.count("\n") == 1
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    compile_formatter = (
        "import numpy as np; from ins_sim.files.fixed_point import format_table; "
        "format_table(np.ones((2, 2)), [1, 2])"
    )
    subprocess.run([sys.executable, "-c", compile_formatter], env=env, check=True)
    assert any(p.name.startswith("fixed_point._format") for p in cache.rglob("*.nbi"))
    assert FIRST_RUN_NOTE not in stderr_of(argv, cache, terminal=True)
