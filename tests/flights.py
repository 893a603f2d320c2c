"""Flights shared by the tests of ``fly``: each scenario is flown once per test process.

Tests that use a flight carry ``pytest.mark.xdist_group`` with the scenario's name, so that
under ``-n 2 --dist loadgroup`` every test of one scenario lands on the worker that flew it.
A test that asks for a flight without that mark would fly JSBSim again on another worker,
silently and slowly: ``flown`` refuses it (conftest.py tells it each test's groups).
"""

import atexit
import functools
import shutil
import tempfile
from pathlib import Path

from ins_sim.flight import fly as flight
from ins_sim.flight.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"
CUT_SHORT_S = {"cruise-1h": 600.0}
"""Flight seconds after the alignment for the scenarios too long to fly whole in the suite."""

_runs = Path(tempfile.mkdtemp(prefix="ins_sim_test_runs_"))
atexit.register(shutil.rmtree, _runs, True)


def scenario_names():
    """Names of the scenario files shipped in scenarios/."""
    return sorted(p.stem for p in SCENARIOS.glob("*.yaml"))


GROUPS = None
"""The xdist_group names of the test running now (conftest.py sets them), None outside one."""


class MissingGroupMark(RuntimeError):
    """A test used a flight without the xdist_group mark that keeps it on its worker."""


def flown(name):
    """(Flight, run directory) of scenarios/NAME.yaml, flown and written once per process;
    MissingGroupMark unless the running test carries pytest.mark.xdist_group(NAME)."""
    if GROUPS is not None and name not in GROUPS:
        raise MissingGroupMark(
            f"the test uses the flight {name!r} without pytest.mark.xdist_group({name!r}): "
            "under -n 2 --dist loadgroup it would fly JSBSim again on another worker"
        )
    return _flown(name)


@functools.cache
def _flown(name):
    result = flight.fly(load_scenario(SCENARIOS / f"{name}.yaml"), duration_s=CUT_SHORT_S.get(name))
    run_dir = _runs / name
    flight.write_flight(result, run_dir)
    return result, run_dir
