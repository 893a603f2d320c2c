"""The Allan deviation of sensor logs (ins_sim/analysis/allan.py, ins_sim/analysis/allan_fit.py
and the ``allan`` command): the project's overlapping Allan deviation against allantools; the
fit recovers the angle random walk and the Gauss-Markov bias instability of a log made with
them within 10 %; the command writes the curve of the log minus the ideal log and the table.

Bound of the bias-instability fit: the variance of a Gauss-Markov bias of correlation time T
estimated from a record of length D has a relative standard error of about sqrt(2 T / D)
(its integral time 2T; Brown and Hwang, Introduction to Random Signals, ch. 2), 5 % for
T = 10 s and D = 2 h, so sigma_m about 2.6 %: 10 % is nearly four standard errors. The white
noise's density is fitted to a fraction of a per cent.
"""

import json

import allantools
import numpy as np
import pandas as pd
import pytest

from ins_sim import cli
from ins_sim.analysis import allan_fit
from ins_sim.analysis.allan import allan_deviation
from ins_sim.files import imu_log, runs
from ins_sim.files.imu_log import ImuLog
from ins_sim.files.outputs import MANIFEST
from ins_sim.flight.stationary import write_stationary_run
from ins_sim.sensors.corrupt import corrupt_run
from ins_sim.sensors.error_model import SensorErrors, corrupt_log

RATE_HZ = 100.0
ARW_DPRH, GYRO_BI_DPH = 0.125, 5.0
VRW_MPSRH, ACCEL_BI_MPS2 = 0.02, 5e-4
TIME_S = 10.0


def test_overlapping_allan_deviation_matches_allantools():
    rng = np.random.default_rng(4)
    y = rng.standard_normal(20_000) + np.cumsum(rng.standard_normal(20_000)) * 1e-2
    m = allan_fit.cluster_sizes(len(y))
    ours = allan_deviation(y, 1.0 / RATE_HZ, m)
    taus, theirs, _, _ = allantools.oadev(y, rate=RATE_HZ, data_type="freq", taus=m / RATE_HZ)
    np.testing.assert_allclose(taus, m / RATE_HZ)
    # the same sums in another order: agreement to rounding
    np.testing.assert_allclose(ours, theirs, rtol=1e-9)


def test_the_fit_recovers_random_walk_and_bias_instability():
    n = int(2 * 3600 * RATE_HZ)
    zero = np.zeros((n, 3))
    log = ImuLog(np.arange(n) / RATE_HZ, zero, zero.copy())
    errors = SensorErrors(
        gyro_arw_dprh=(ARW_DPRH,) * 3,
        gyro_bias_instability_dph=(GYRO_BI_DPH,) * 3,
        gyro_bias_time_s=(TIME_S,) * 3,
        accel_vrw_mpsrh=(VRW_MPSRH,) * 3,
        accel_bias_instability_mps2=(ACCEL_BI_MPS2,) * 3,
        accel_bias_time_s=(TIME_S,) * 3,
    )
    out = corrupt_log(log, errors, seed=21)
    y = np.column_stack([out.omega_dps * 3600.0, out.f_mps2])
    curve = allan_fit.measure(y, 1.0 / RATE_HZ)
    for channel in range(6):
        fit = allan_fit.fit(curve, channel, 1.0 / RATE_HZ, n / RATE_HZ)
        gyro = channel < 3
        # white noise density in the channel's units: deg/h sqrt(s) (60 per deg/sqrt(h)),
        # m/s^2 sqrt(s) (1/60 per m/s/sqrt(h))
        white = ARW_DPRH * 60.0 if gyro else VRW_MPSRH / 60.0
        sigma = GYRO_BI_DPH if gyro else ACCEL_BI_MPS2
        assert fit.white == pytest.approx(white, rel=0.10), channel
        assert fit.markov_sigma == pytest.approx(sigma, rel=0.10), channel
        assert fit.detected == {"quantum": False, "white": True, "markov": True, "walk": False}


def white_noise_fits(records, monkeypatch=None, detection_se=None):
    """The fits of ``records`` channels of 10 min of white noise alone (ARW 0.125 deg/sqrt(h)
    in deg/h), with allan_fit.DETECTION_SE replaced by ``detection_se`` when given."""
    if detection_se is not None:
        monkeypatch.setattr(allan_fit, "DETECTION_SE", detection_se)
    n = int(600 * RATE_HZ)
    rng = np.random.default_rng(8)
    y = rng.standard_normal((n, records)) * ARW_DPRH * 60.0 * np.sqrt(RATE_HZ)
    curve = allan_fit.measure(y, 1.0 / RATE_HZ)
    return [allan_fit.fit(curve, k, 1.0 / RATE_HZ, n / RATE_HZ) for k in range(records)]


def test_white_noise_alone_fits_no_other_term(monkeypatch):
    """A Monte Carlo of 10 records of white noise: every fit detects the white term (within
    5 % of the truth) and no other. Keeping every term the least squares finds (a detection
    bound of 0 standard errors, as before) reports spurious terms in most records."""
    fits = white_noise_fits(10)
    for fit in fits:
        assert fit.detected == {"quantum": False, "white": True, "markov": False, "walk": False}
        assert fit.white == pytest.approx(ARW_DPRH * 60.0, rel=0.05)
        assert fit.markov_time_s is None and fit.markov_sigma == fit.quantum == fit.walk == 0.0
    kept = white_noise_fits(10, monkeypatch, detection_se=0.0)
    spurious = sum(any(f.detected[t] for t in ("quantum", "markov", "walk")) for f in kept)
    assert spurious >= 5


def test_quantisation_and_rate_random_walk_are_detected():
    """Gyro quantisation and accelerometer rate random walk that the settings have are found
    (within 10 %), and the terms they do not have are not detected."""
    n = int(1800 * RATE_HZ)
    zero = np.zeros((n, 3))
    log = ImuLog(np.arange(n) / RATE_HZ, zero, zero.copy())
    quantum_rad, rrw_mps2rh = 1e-5, 1e-3
    errors = SensorErrors(
        gyro_arw_dprh=(ARW_DPRH,) * 3,
        gyro_quantum_rad=(quantum_rad,) * 3,
        accel_vrw_mpsrh=(VRW_MPSRH,) * 3,
        accel_rrw_mps2rh=(rrw_mps2rh,) * 3,
    )
    out = corrupt_log(log, errors, seed=5)
    curve = allan_fit.measure(np.column_stack([out.omega_dps * 3600.0, out.f_mps2]), 0.01)
    gyro = allan_fit.fit(curve, 0, 1.0 / RATE_HZ, n / RATE_HZ)
    accel = allan_fit.fit(curve, 3, 1.0 / RATE_HZ, n / RATE_HZ)
    assert gyro.detected == {"quantum": True, "white": True, "markov": False, "walk": False}
    assert accel.detected == {"quantum": False, "white": True, "markov": False, "walk": True}
    # the quantum in deg/h s (rad -> deg -> deg/h), the walk in m/s^2/sqrt(s) (1/60 per sqrt(h))
    assert gyro.quantum == pytest.approx(np.degrees(quantum_rad) * 3600.0, rel=0.10)
    assert accel.walk == pytest.approx(rrw_mps2rh / 60.0, rel=0.10)


def test_the_command_writes_the_curve_and_the_table(tmp_path, capsys):
    run = tmp_path / "rest"
    write_stationary_run(run, 55.7, 37.6, 150.0, -30.0, 0.4, 0.0, 1200.0, 180.0)
    errors = SensorErrors(gyro_arw_dprh=(ARW_DPRH,) * 3, accel_vrw_mpsrh=(VRW_MPSRH,) * 3)
    corrupt_run(run, errors, 5, "noisy")
    assert cli.main(["allan", str(run), "--imu", "noisy"]) == 0
    out = run / "allan-noisy"
    assert sorted(p.name for p in out.iterdir() if p.name != MANIFEST) == [
        "allan.csv",
        "allan.html",
        "allan.json",
        "allan.png",
    ]
    curve = pd.read_csv(out / "allan.csv")
    ideal = imu_log.read_log(run / runs.IMU_NAME)
    noisy = imu_log.read_log(run / "imu-noisy.txt")
    m = np.rint(curve["tau_s"].to_numpy() * RATE_HZ).astype(int)
    expected = allan_deviation((noisy.omega_dps - ideal.omega_dps)[:, 1] * 3600.0, 0.01, m)
    np.testing.assert_allclose(curve["gyro_z2_adev"], expected, rtol=1e-9, atol=1e-12)
    # the white noise's model is N/sqrt(tau)
    np.testing.assert_allclose(
        curve["gyro_z2_model"], ARW_DPRH * 60.0 / np.sqrt(curve["tau_s"]), rtol=1e-6
    )
    fits = json.loads((out / "allan.json").read_text())["fits"]
    assert fits[0]["white_fitted"] == pytest.approx(ARW_DPRH, rel=0.05)
    assert fits[3]["white_fitted"] == pytest.approx(VRW_MPSRH, rel=0.05)
    assert fits[0]["white_settings"] == ARW_DPRH
    assert fits[0]["markov_sigma_fitted"] is None and fits[3]["walk_fitted"] is None
    lines = capsys.readouterr().out.splitlines()
    row = {
        tuple(line.split()[:3]): line.split()[3:]
        for line in lines
        if line.startswith(("gyro", "accel"))
    }
    assert row[("gyro", "z1", "white")][0] == "deg/sqrt(h)"
    assert float(row[("gyro", "z1", "white")][1]) == pytest.approx(ARW_DPRH, rel=0.05)
    assert row[("gyro", "z1", "markov_sigma")] == ["deg/h", "not", "detected", "0"]
    assert row[("accel", "z1", "walk")] == ["m/s^2/sqrt(h)", "not", "detected", "0"]
    assert lines[-2].startswith("not detected: the fitted term lies within 4 standard errors")


def test_a_log_without_its_settings_is_one_line(tmp_path, capsys):
    run = tmp_path / "rest"
    write_stationary_run(run, 55.7, 37.6, 150.0, -30.0, 0.4, 0.0, 120.0, 60.0)
    (run / "imu-other.txt").write_bytes((run / runs.IMU_NAME).read_bytes())
    assert cli.main(["allan", str(run), "--imu", "other"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith("no sensor_errors entry records imu-other.txt") and "\n" not in err
    assert not (run / "allan-other").exists()
