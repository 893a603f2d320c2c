"""Study ``outage`` (ins_sim.studies.outage) on tests/aided_flight.py's rest_then_flight (the
alignment at rest, a run-up and S-turns), with the tactical model's matched part
(tests/filter_mc.py's ERRORS) and 1 Hz fixes: the outage windows where the protocol puts them,
counted again from the fixes' gaps; each outage's largest drift recomputed here from the
navigation and the truth (tests/filter_mc.py's errors_of, not scoring.nav_errors); the ratio
RMS drift / RMS sigma near 1 for the matched filter, and far above it for a filter told a
navigation-grade IMU (the check can fail). Then the command's one-line errors, and a receiver
recorded in run.json (``--gnss NAME``) reaching the page with its seed."""

import numpy as np
import pytest
from aided_flight import ALT_M, LAT_DEG, LON_DEG, rest_then_flight
from filter_mc import ERRORS, errors_of

from ins_sim.app import corrupt as corrupt_app
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping, errors_to_mapping
from ins_sim.sensors.gnss import GnssSettings
from ins_sim.studies import outage

pytestmark = pytest.mark.xdist_group("filter")
"""One worker for the filter's tests: its compiled loop is compiled once (about 20 s cold)."""

ALIGN_S, DURATION_S = 180.0, 1040.0
"""Alignment, then CONVERGE_S (300 s) with GNSS and three outages in each phasing."""
RECEIVER = GnssSettings(sigma_m=(2.1, 3.6), vel_sigma_mps=0.05)
CONFIG = NavigatorConfig(method="precise", align_s=ALIGN_S)
START = StartPoint(LAT_DEG, LON_DEG, ALT_M)


def _fly(told):
    ideal, truth = rest_then_flight(ALIGN_S, DURATION_S)
    bad = corrupt_log(ideal, ERRORS, 7)
    return outage.fly_outages(
        bad, ideal, truth, START, CONFIG, told, RECEIVER, 5, 100.0, "integrating"
    )


def told_better():
    """ERRORS with every bias and noise a hundred times smaller (the correlation times kept):
    a filter told a better IMU than the log's."""
    settings = errors_to_mapping(ERRORS)
    return errors_from_mapping(
        {
            k: v if k.endswith("_time_s") else (np.asarray(v) / 100.0).tolist()
            for k, v in settings.items()
        },
        "test",
    )


@pytest.fixture(scope="module")
def matched():
    return _fly(ERRORS)


@pytest.mark.slow
def test_the_windows_are_the_protocol_s(matched):
    per_outage, flown = matched
    for phase_s in outage.PHASES_S:
        fix_t = flown[phase_s][2]["t_s"].to_numpy()
        gaps = np.flatnonzero(np.diff(fix_t) > 1.5)
        # a gap from the fix before the outage to the first one after: 61 s at 1 Hz
        starts = fix_t[gaps] + 1.0
        assert np.allclose(np.diff(fix_t)[gaps], 61.0)
        expected = ALIGN_S + 300.0 + phase_s + 180.0 * np.arange(3)
        assert np.allclose(starts, expected), (phase_s, starts)
        mine = per_outage[per_outage["phase_s"] == phase_s]
        assert np.allclose(mine["start_s"], expected)
        # the sigma is taken at the last grid point before the fix that ends the outage
        assert np.allclose(mine["sigma_at_s"], expected + 59.0)


@pytest.mark.slow
def test_the_largest_drifts_recomputed(matched):
    per_outage, flown = matched
    for phase_s in outage.PHASES_S:
        result = flown[phase_s][0]
        frame = result.navigation.frame
        _ideal, truth = rest_then_flight(ALIGN_S, DURATION_S)
        t = frame["t_s"].to_numpy()
        truth_rows = truth.set_index(np.round(truth["t_s"] * 100).astype(int))
        truth_rows = truth_rows.loc[np.round(t * 100).astype(int)].reset_index(drop=True)
        e = errors_of(frame, truth_rows)
        d_psi = np.mod(frame["psi_deg"].to_numpy() - truth_rows["psi_deg"].to_numpy() + 180, 360)
        heading_arcmin = np.abs(d_psi - 180.0) * 60.0
        mine = per_outage[per_outage["phase_s"] == phase_s]
        for row in mine.itertuples():
            inside = (t >= row.start_s - 1e-6) & (t <= row.sigma_at_s + 1e-6)
            assert np.isclose(row.drift_horizontal_m, np.hypot(e[inside, 0], e[inside, 1]).max())
            assert np.isclose(row.drift_vertical_m, np.abs(e[inside, 2]).max())
            assert np.isclose(row.drift_velocity_mps, np.hypot(e[inside, 3], e[inside, 4]).max())
            assert np.isclose(row.drift_heading_arcmin, heading_arcmin[inside].max(), rtol=1e-4)


@pytest.mark.slow
def test_the_matched_filter_s_ratio_is_near_one_and_a_wrong_one_s_is_not(matched):
    # 9 outages of a 2-dimensional error: a chi^2 of 18 degrees of freedom, the RMS's relative
    # spread 1/sqrt(36) = 17 %; the outages share the flight's heading and bias errors, which
    # widens it, and the largest drift is at least the end's: a loose [0.6, 1.7]
    table = outage.summary(matched[0])
    overall = table[table["phasing"] == "all"].iloc[0]
    for name in ("horizontal", "vertical", "velocity"):
        assert 0.6 < overall[f"ratio_{name}"] < 1.7, (name, overall[f"ratio_{name}"])
    wrong = outage.summary(_fly(told_better())[0])
    assert wrong[wrong["phasing"] == "all"].iloc[0]["ratio_horizontal"] > 3.0


def test_bad_input_is_one_line_and_exit_2(tmp_path, make_run, run_cli):
    run = make_run(tmp_path / "run", duration_s=200.0)
    status, _out, err = run_cli("study", "outage", run)
    assert status == 2 and "--imu" in err and len(err.strip().splitlines()) == 1, err
    corrupt_app.run(
        run, errors=errors_from_mapping({"preset": "tactical"}, "test"), seed=1, preset="tactical"
    )
    status, _out, err = run_cli("study", "outage", run, "--gnss", "nosuch")
    assert status == 2 and "--gnss" in err and "nosuch" in err, err
    status, _out, err = run_cli("study", "outage", run, "--out", tmp_path / "out")
    assert status == 2 and "imu-tactical.txt" in err and "too short" in err, err
    assert not (tmp_path / "out").exists()
    status, _out, err = run_cli("study", "budget", run, "--imu", "imu-tactical.txt")
    assert status == 2 and "--imu" in err, err


@pytest.mark.slow
def test_the_receiver_of_a_recorded_gnss_name(tmp_path, make_run, run_cli):
    from ins_sim.app import gnss as gnss_app

    run = make_run(tmp_path / "run", duration_s=720.0)
    gnss_app.write_gnss(
        run, GnssSettings(sigma_m=(1.5, 2.5), vel_sigma_mps=0.04), seed=3, name="rx"
    )
    corrupt_app.run(
        run, errors=errors_from_mapping({"preset": "tactical"}, "test"), seed=1, preset="tactical"
    )
    status, _out, err = run_cli("study", "outage", run, "--gnss", "rx", "--out", tmp_path / "out")
    assert status == 0, err
    page = (tmp_path / "out" / "outage.md").read_text()
    assert "run.json gnss.rx" in page and "white 1.5 m horizontal and 2.5 m" in page
    assert "seed 3" in page
    assert "scale factors and misalignments are among the filter's states" in page
    table = np.genfromtxt(tmp_path / "out" / "outage.csv", delimiter=",", names=True, dtype=None)
    assert list(table["outages"]) == [1, 1, 1, 3]
