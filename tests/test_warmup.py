"""``ins-sim warmup`` fills numba's cache: afterwards, a fresh process on that cache navigates a
run of its own (plain, and aided by GNSS) loading every kernel it runs and compiling none, by
numba's own counters, and writes the same bytes as the same navigate on the tests' cache."""

import json
import os
import subprocess
import sys

import pytest

from ins_sim.cli import main

PROBE = """
import json, sys
from numba.core.registry import CPUDispatcher
from ins_sim.cli import main
run, out = sys.argv[1:3]
for argv in (["gnss", run], ["navigate", run, "--no-report", "--out", out],
             ["navigate", run, "--gnss", "gnss", "--imu-model", "tactical", "--name", "aided",
              "--no-report", "--out", out]):
    assert main(argv) == 0, argv
stats = {}
for name, module in list(sys.modules.items()):
    for key, value in list(vars(module).items()) if name.startswith("ins_sim.") else ():
        if isinstance(value, CPUDispatcher) and value.signatures:
            s = value.stats
            stats[f"{name}.{key}"] = [sum(s.cache_hits.values()), sum(s.cache_misses.values())]
print(json.dumps(stats))
"""
"""Navigate the run argv[1] into argv[2] (plain and aided), then print numba's cache hits and
misses of every ins_sim dispatcher that ran."""


@pytest.mark.slow
def test_after_warmup_a_navigate_in_a_fresh_process_compiles_nothing(tmp_path, make_run, capsys):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba-cache")}
    warm = subprocess.run(
        [sys.executable, "-m", "ins_sim", "warmup"], env=env, capture_output=True, text=True
    )
    assert warm.returncode == 0, warm.stderr
    assert warm.stdout.startswith("compiled "), warm.stdout
    run = make_run(tmp_path / "run", lat_deg=21.3, lon_deg=-157.9, alt_m=5.0, duration_s=260.0)
    probe = subprocess.run(
        [sys.executable, "-c", PROBE, str(run), str(tmp_path / "warm")],
        env=env,
        capture_output=True,
        text=True,
    )
    assert probe.returncode == 0, probe.stderr
    stats = json.loads(probe.stdout.splitlines()[-1])
    for kernel in (
        "navigator._manual_kernel",
        "filter_kernel.filter_kernel",
        "fixed_point._format",
    ):
        assert any(name.endswith(kernel) for name in stats), (kernel, sorted(stats))
    assert all(misses == 0 and hits > 0 for hits, misses in stats.values()), stats
    tests = tmp_path / "tests"  # the same navigates on the tests' cache, in this process
    plain = ["navigate", str(run), "--no-report", "--out", str(tests)]
    assert main(plain) == 0
    assert main([*plain, "--gnss", "gnss", "--imu-model", "tactical", "--name", "aided"]) == 0
    capsys.readouterr()
    for name in ("nav.csv", "errors.csv", "summary.json", "nav-aided.csv", "filter-aided.csv"):
        assert (tmp_path / "warm" / name).read_bytes() == (tests / name).read_bytes(), name
