"""What the tests share: the command line run in process (``run_cli``), stationary run
directories made from the formulas (``make_run``), the ``slow`` marker, and the guard that
keeps a test from flying a scenario its worker has not flown (flights.flown)."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import flights

SLOW_S = 5.0
"""A test marked ``slow`` takes longer than this on 2 cores (``pytest -m "not slow"`` leaves
them out of a quick round; ``make test`` runs them all)."""


def pytest_configure(config):
    config.addinivalue_line(
        "markers", f"slow: takes more than {SLOW_S:g} s (deselect with -m 'not slow')"
    )


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    """Tell flights.flown which flights the test's xdist_group marks put on its worker."""
    flights.GROUPS = {mark.args[0] for mark in item.iter_markers("xdist_group") if mark.args}


def pytest_runtest_teardown(item):
    flights.GROUPS = None


@pytest.fixture
def run_cli(capsys):
    """run_cli(*argv) -> (exit status, stdout, stderr) of the command line run in process."""
    from ins_sim import cli

    def run(*argv):
        capsys.readouterr()
        status = cli.main([str(a) for a in argv])
        captured = capsys.readouterr()
        return status, captured.out, captured.err

    return run


@pytest.fixture(scope="session")
def make_run():
    """make_run(folder, lat_deg=55.7, lon_deg=37.6, alt_m=150.0, duration_s=200.0,
    align_s=180.0, truth=True, lines=None) -> folder: a stationary run directory written as
    the ``stationary`` command writes it (psi -30 deg, theta 0.45 deg, gamma 0); without its
    truth.csv when ``truth`` is False, with imu.txt's lines {number: text} replaced."""
    from ins_sim.flight.stationary import write_stationary_run

    def make(
        folder,
        lat_deg=55.7,
        lon_deg=37.6,
        alt_m=150.0,
        duration_s=200.0,
        align_s=180.0,
        truth=True,
        lines=None,
    ):
        folder = Path(folder)
        write_stationary_run(folder, lat_deg, lon_deg, alt_m, -30.0, 0.45, 0.0, duration_s, align_s)
        if not truth:
            (folder / "truth.csv").unlink()
        if lines:
            text = (folder / "imu.txt").read_text().splitlines()
            for number, line in lines.items():
                text[number - 1] = line
            (folder / "imu.txt").write_text("\n".join(text) + "\n")
        return folder

    return make
