"""The first run on an empty numba cache says, once, on stderr, that it compiles; the next run
on that cache, which loads the compiled kernels, says nothing and writes the same bytes."""

import os
import subprocess
import sys

import pytest

from ins_sim.cli import FIRST_RUN_NOTE


@pytest.mark.slow
def test_the_first_run_says_it_compiles_and_the_next_does_not(tmp_path, make_run):
    run = make_run(tmp_path / "run", duration_s=190.0)
    cache = tmp_path / "numba-cache"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    outputs = []
    for k in range(2):
        out = tmp_path / f"out-{k}"
        done = subprocess.run(
            [sys.executable, "-m", "ins_sim", "navigate", run, "--no-report", "--out", out],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
        outputs.append((done.stderr, (out / "nav.csv").read_bytes()))
        if k == 0:
            compiled = sorted(p.name for p in cache.rglob("*.nbi"))
    assert FIRST_RUN_NOTE in outputs[0][0]
    assert any(name.startswith("fixed_point._format") for name in compiled), compiled
    assert FIRST_RUN_NOTE not in outputs[1][0]
    assert outputs[0][1] == outputs[1][1]
