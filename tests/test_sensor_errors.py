"""The sensor error model: each term does what it says, checked against its definition or the
closed form of its Allan deviation (IEEE Std 952-1997, annex C); presets, determinism, bad input.

Statistical checks use fixed seeds, so they pass or fail the same way on every run; each
tolerance is several times the estimator's own scatter, stated beside it.
"""

import json
import math

import numpy as np
import pytest

from ins_sim import cli
from ins_sim.analysis.allan import (
    allan_deviation,
    markov_deviation,
    walk_deviation,
    white_deviation,
)
from ins_sim.constants import DEG_RAD, HOUR_S, PPM, SQRT_HOUR_S, STANDARD_GRAVITY_MPS2
from ins_sim.exceptions import InputError
from ins_sim.files import imu_log, runs, tables
from ins_sim.files.imu_log import ImuLog, format_log
from ins_sim.flight import stationary
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.error_model import (
    SensorErrors,
    corrupt_log,
    errors_from_mapping,
    errors_to_mapping,
)
from ins_sim.sensors.presets import PRESETS

DPH = 1.0 / HOUR_S  # deg/s per deg/h
LOG_DPS = 1e-12  # the log's rounding of rates, deg/s (imu_log.DECIMALS)
LOG_MPS2 = 1e-9  # the log's rounding of specific force, m/s^2
RATE_HZ = 100.0
LAT_DEG, LON_DEG, ALT_M = 55.7, 37.6, 150.0


def zero_log(duration_s, rate_hz=RATE_HZ):
    """A log of zero rate and force: what remains after corrupting it is the error alone."""
    n = int(round(duration_s * rate_hz))
    return ImuLog(t_s=np.arange(n) / rate_hz, omega_dps=np.zeros((n, 3)), f_mps2=np.zeros((n, 3)))


def moving_log(duration_s=60.0):
    """Rates and forces that change sign on every axis, for the multiplicative terms."""
    n = int(round(duration_s * RATE_HZ))
    t = np.arange(n) / RATE_HZ
    phases = np.array([0.0, 1.0, 2.0])
    omega = 20.0 * np.sin(0.7 * t[:, None] + phases)
    f = np.array([0.0, 0.0, 9.81]) + 3.0 * np.cos(0.4 * t[:, None] + phases)
    return ImuLog(t_s=t, omega_dps=omega, f_mps2=f)


def test_bias_shifts_the_mean_by_its_value(tmp_path):
    log, _ = stationary.stationary(LAT_DEG, LON_DEG, ALT_M, -30.0, 0.45, 0.1, 60.0)
    errors = errors_from_mapping(
        {"gyro_bias_dph": [1.0, -2.0, 0.5], "accel_bias_mps2": [1e-3, -2e-3, 5e-4]}, "test"
    )
    path = tmp_path / "imu-bias.txt"
    imu_log.write_log(path, corrupt_log(log, errors, seed=0))
    back = imu_log.read_log(path)
    shift_dph = (back.omega_dps - log.omega_dps).mean(axis=0) / DPH
    shift_mps2 = (back.f_mps2 - log.f_mps2).mean(axis=0)
    assert np.allclose(shift_dph, [1.0, -2.0, 0.5], rtol=0, atol=LOG_DPS / DPH)
    assert np.allclose(shift_mps2, [1e-3, -2e-3, 5e-4], rtol=0, atol=LOG_MPS2)


def test_scale_factor_scales_each_axis():
    log = moving_log()
    scale_ppm = np.array([1000.0, -2500.0, 300.0])
    errors = errors_from_mapping(
        {"gyro_scale_factor_ppm": list(scale_ppm), "accel_scale_factor_ppm": list(-scale_ppm)},
        "test",
    )
    out = corrupt_log(log, errors, seed=0)
    assert np.allclose(out.omega_dps, log.omega_dps * (1.0 + scale_ppm * PPM), rtol=1e-14, atol=0)
    assert np.allclose(out.f_mps2, log.f_mps2 * (1.0 - scale_ppm * PPM), rtol=1e-14, atol=0)


def test_misalignment_couples_axis_i_to_input_j():
    log = moving_log()
    m = [[0.0, 1e-3, -2e-3], [3e-3, 0.0, 4e-4], [-5e-4, 6e-4, 0.0]]
    out = corrupt_log(log, errors_from_mapping({"gyro_misalignment_rad": m}, "test"), seed=0)
    for i in range(3):
        expected = log.omega_dps[:, i] + sum(
            m[i][j] * log.omega_dps[:, j] for j in range(3) if j != i
        )
        assert np.allclose(out.omega_dps[:, i], expected, rtol=1e-14, atol=1e-14)
    assert np.array_equal(out.f_mps2, log.f_mps2)


def test_white_noise_has_its_density_at_tau_one_second():
    # One hour at 100 Hz: the overlapping estimate at tau = 1 s has ~1 % scatter, tolerance 5 %.
    arw_dprh, vrw_mpsrh = 0.3, 0.2
    out = corrupt_log(
        zero_log(3600.0),
        errors_from_mapping(
            {"gyro_arw_dprh": [arw_dprh] * 3, "accel_vrw_mpsrh": [vrw_mpsrh] * 3}, "test"
        ),
        seed=11,
    )
    dt = 1.0 / RATE_HZ
    gyro = allan_deviation(out.omega_dps, dt, [int(RATE_HZ)])[0]
    accel = allan_deviation(out.f_mps2, dt, [int(RATE_HZ)])[0]
    assert np.allclose(gyro, white_deviation(arw_dprh / SQRT_HOUR_S, 1.0), rtol=0.05)
    assert np.allclose(accel, white_deviation(vrw_mpsrh / SQRT_HOUR_S, 1.0), rtol=0.05)
    # Per-sample sigma N/sqrt(dt): the log holds interval means.
    assert np.allclose(out.omega_dps.std(axis=0), arw_dprh / SQRT_HOUR_S / math.sqrt(dt), rtol=0.01)
    slope = np.diff(np.log(allan_deviation(out.omega_dps, dt, [1, 1000]).mean(axis=1))) / math.log(
        1000.0
    )
    assert slope == pytest.approx(-0.5, abs=0.05)


@pytest.mark.parametrize(
    "rate_hz, time_s, duration_s, m",
    [
        (100.0, 10.0, 7200.0, [100, 500, 1000, 1900, 4000]),
        (1.0, 200.0, 360000.0, [20, 100, 200, 380, 800]),
        (100.0, 0.02, 600.0, [1, 2, 4, 10]),
    ],
)
def test_gauss_markov_bias_follows_its_allan_curve(rate_hz, time_s, duration_s, m):
    # dt/T = 1e-3 (series branch of the discretisation), 5e-3 and 0.5 (closed branch; at
    # tau = dt the interval MEAN's Allan deviation is 0.77 of point samples', so sampling the
    # process instead of averaging it would fail here). Records of 720, 1800 and 30000
    # correlation times, three axes averaged: scatter ~4 % at the largest tau, tolerance
    # 10 %. The curve's maximum near 1.9 T is the "flat floor".
    sigma_dph = 2.0
    errors = errors_from_mapping(
        {"gyro_bias_instability_dph": [sigma_dph] * 3, "gyro_bias_time_s": [time_s] * 3}, "test"
    )
    out = corrupt_log(zero_log(duration_s, rate_hz), errors, seed=5)
    m = np.array(m)
    measured = allan_deviation(out.omega_dps / DPH, 1.0 / rate_hz, m).mean(axis=1)
    expected = markov_deviation(sigma_dph, time_s, m / rate_hz)
    assert np.allclose(measured, expected, rtol=0.10)
    # Variance of one interval mean: D(dt)/dt^2 = 2 sigma^2 (x - 1 + exp(-x))/x^2, x = dt/T.
    x = 1.0 / (rate_hz * time_s)
    mean_sigma = sigma_dph * math.sqrt(2.0 * (x - 1.0 + math.exp(-x)) / x**2)
    assert out.omega_dps.std() / DPH == pytest.approx(mean_sigma, rel=0.10)


def test_rate_random_walk_has_slope_one_half():
    # 100 h at 1 Hz: at tau = 1000 s the record holds 360 clusters; scatter ~5 %, tolerance 10 %.
    rrw_dphrh = 0.5
    accel_rrw = 1e-4
    out = corrupt_log(
        zero_log(360000.0, 1.0),
        errors_from_mapping(
            {"gyro_rrw_dphrh": [rrw_dphrh] * 3, "accel_rrw_mps2rh": [accel_rrw] * 3}, "test"
        ),
        seed=3,
    )
    m = np.array([10, 100, 1000])
    gyro = allan_deviation(out.omega_dps / DPH, 1.0, m).mean(axis=1)
    accel = allan_deviation(out.f_mps2, 1.0, m).mean(axis=1)
    assert np.allclose(gyro, walk_deviation(rrw_dphrh / SQRT_HOUR_S, m), rtol=0.10)
    assert np.allclose(accel, walk_deviation(accel_rrw / SQRT_HOUR_S, m), rtol=0.10)
    slope = np.diff(np.log(gyro[[0, 2]])) / math.log(100.0)
    assert slope == pytest.approx(0.5, abs=0.05)


def test_quantisation_outputs_whole_quanta_and_carries_the_remainder():
    log = moving_log()
    q_rad, q_mps = 1e-6, 1e-4
    out = corrupt_log(
        log,
        errors_from_mapping(
            {"gyro_quantum_rad": [q_rad] * 3, "accel_quantum_mps": [q_mps] * 3}, "test"
        ),
        0,
    )
    dt = 1.0 / RATE_HZ
    quanta = out.omega_dps * dt * DEG_RAD / q_rad
    assert np.abs(quanta - np.rint(quanta)).max() < 1e-6
    drift = np.cumsum((out.omega_dps - log.omega_dps) * dt, axis=0) * DEG_RAD
    assert np.abs(drift).max() <= q_rad / 2.0 * (1.0 + 1e-6)
    drift = np.cumsum((out.f_mps2 - log.f_mps2) * dt, axis=0)
    assert np.abs(drift).max() <= q_mps / 2.0 * (1.0 + 1e-6)


def test_turn_on_bias_is_constant_in_a_run_and_has_its_sigma_over_runs():
    # 600 runs x 3 axes: the sample sigma scatters by 1/sqrt(2 * 1800) ~ 1.7 %; tolerance 10 %.
    sigma_dph, sigma_mps2 = 10.0, 1e-3
    errors = errors_from_mapping(
        {"gyro_turn_on_bias_dph": [sigma_dph] * 3, "accel_turn_on_bias_mps2": [sigma_mps2] * 3}, "t"
    )
    log = zero_log(0.05)
    draws = np.array([corrupt_log(log, errors, seed).omega_dps for seed in range(600)])
    assert np.ptp(draws, axis=1).max() == 0.0
    assert draws[:, 0, :].std() / DPH == pytest.approx(sigma_dph, rel=0.10)
    assert abs(draws[:, 0, :].mean() / DPH) < 4.0 * sigma_dph / math.sqrt(1800)


def test_same_seed_same_bytes_and_terms_keep_their_own_streams():
    log = zero_log(10.0)
    errors = errors_from_mapping(
        {
            "preset": "tactical",
            "gyro_rrw_dphrh": [1, 1, 1],
            "gyro_bias_instability_dph": [1, 1, 1],
            "gyro_bias_time_s": [60, 60, 60],
        },
        "test",
    )
    assert format_log(corrupt_log(log, errors, 7)) == format_log(corrupt_log(log, errors, 7))
    assert format_log(corrupt_log(log, errors, 7)) != format_log(corrupt_log(log, errors, 8))
    gyro_only = errors_from_mapping({"gyro_arw_dprh": [0.1] * 3}, "test")
    both = errors_from_mapping({"gyro_arw_dprh": [0.1] * 3, "accel_vrw_mpsrh": [0.1] * 3}, "test")
    assert np.array_equal(
        corrupt_log(log, gyro_only, 7).omega_dps, corrupt_log(log, both, 7).omega_dps
    )


def test_no_errors_leave_the_log_untouched():
    log = moving_log(5.0)
    out = corrupt_log(log, SensorErrors(), seed=1)
    assert np.array_equal(out.omega_dps, log.omega_dps) and np.array_equal(out.f_mps2, log.f_mps2)


@pytest.mark.parametrize("name", list(PRESETS))
def test_presets_round_trip_and_navigate(name):
    errors = errors_from_mapping({"preset": name}, "test")
    assert errors_from_mapping(json.loads(json.dumps(errors_to_mapping(errors))), "test") == errors
    log, _ = stationary.stationary(LAT_DEG, LON_DEG, ALT_M, -30.0, 0.45, 0.0, 240.0)
    out = corrupt_log(log, errors, seed=1)
    arw = np.asarray(errors.gyro_arw_dprh)
    measured = (out.omega_dps - out.omega_dps.mean(axis=0)).std(axis=0)
    assert np.allclose(measured, arw / SQRT_HOUR_S * math.sqrt(RATE_HZ), rtol=0.05, atol=1e-6)
    result = navigate(out, StartPoint(LAT_DEG, LON_DEG, ALT_M), NavigatorConfig(align_s=180.0))
    assert len(result.frame) == 6000


def test_preset_figures_match_their_sheets():
    tactical = PRESETS["tactical"]["errors"]
    assert tactical["accel_vrw_mpsrh"][0] == pytest.approx(0.065 * 0.3048)  # 0.065 ft/s/sqrt(h)
    assert tactical["accel_turn_on_bias_mps2"][0] == pytest.approx(1e-3 * 9.80665)  # 1 mg
    consumer = PRESETS["consumer"]["errors"]
    assert consumer["gyro_arw_dprh"][0] == pytest.approx(0.3)  # 0.005 deg/s/sqrt(Hz)
    assert consumer["accel_vrw_mpsrh"][0] == pytest.approx(400e-6 * STANDARD_GRAVITY_MPS2 * 60.0)


@pytest.mark.parametrize(
    "mapping, words",
    [
        ({"gyro_bias": [1, 2, 3]}, "unknown key 'gyro_bias'"),
        ({"preset": "military"}, "unknown preset 'military'"),
        ({"gyro_bias_dph": [1, 2]}, "key gyro_bias_dph: expected 3 numbers"),
        ({"accel_bias_mps2": 0.1}, "key accel_bias_mps2: expected 3 numbers"),
        ({"gyro_arw_dprh": [0.1, -0.1, 0.1]}, "key gyro_arw_dprh: must not be negative"),
        (
            {"accel_vrw_mpsrh": [0.1, 0.1, float("nan")]},
            "key accel_vrw_mpsrh: expected finite numbers",
        ),
        ({"gyro_bias_dph": [1, True, 3]}, "expected finite numbers"),
        ({"gyro_misalignment_rad": [[1e-3, 0, 0], [0, 0, 0], [0, 0, 0]]}, "diagonal must be zero"),
        ({"gyro_misalignment_rad": [1, 2, 3]}, "expected 9 numbers (the matrix row by row)"),
        ({"accel_bias_instability_mps2": [1e-4] * 3}, "key accel_bias_time_s: axis z1"),
    ],
)
def test_bad_settings_name_the_key(mapping, words):
    with pytest.raises(InputError, match="scenario.yaml") as info:
        errors_from_mapping(mapping, "scenario.yaml")
    assert words in str(info.value)


def stationary_run(make_run, tmp_path, duration_s=200.0):
    """(run directory, its imu.txt as written) of an aircraft at rest at the test's point."""
    run = make_run(
        tmp_path / "run", lat_deg=LAT_DEG, lon_deg=LON_DEG, alt_m=ALT_M, duration_s=duration_s
    )
    return run, imu_log.read_log(run / runs.IMU_NAME)


def test_corrupt_command_writes_the_log_and_records_the_settings(tmp_path, capsys, make_run):
    run, log = stationary_run(make_run, tmp_path)
    assert (
        cli.main(
            [
                "corrupt",
                str(run),
                "--preset",
                "tactical",
                "--seed",
                "4",
                "--gyro-bias-dph",
                "-1,0,2",
            ]
        )
        == 0
    )
    settings = tables.read_json(run / runs.SETTINGS_NAME)
    entry = settings["sensor_errors"]["tactical"]
    expected = errors_from_mapping({"preset": "tactical", "gyro_bias_dph": [-1, 0, 2]}, "test")
    assert (
        entry["imu"] == "imu-tactical.txt" and entry["seed"] == 4 and entry["preset"] == "tactical"
    )
    assert errors_from_mapping(entry["errors"], "run.json") == expected
    written = imu_log.read_log(run / "imu-tactical.txt")
    direct = corrupt_log(log, expected, 4)
    assert np.abs(written.omega_dps - direct.omega_dps).max() <= LOG_DPS
    assert np.abs(written.f_mps2 - direct.f_mps2).max() <= LOG_MPS2
    assert settings["start"] == {"lat_deg": LAT_DEG, "lon_deg": LON_DEG, "alt_m": ALT_M}
    assert (
        cli.main(["corrupt", str(run), "--accel-vrw-mpsrh", "0.01,0.01,0.01", "--name", "vrw"]) == 0
    )
    assert set(tables.read_json(run / runs.SETTINGS_NAME)["sensor_errors"]) == {"tactical", "vrw"}
    assert cli.main(["navigate", str(run), "--imu", "imu-vrw.txt"]) == 0
    assert "imu-vrw.txt" in capsys.readouterr().out


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--preset", "bogus"], "--preset: unknown preset 'bogus'"),
        (["--gyro-bias-dph", "1,2"], "--gyro-bias-dph: expected 3 numbers"),
        (["--accel-vrw-mpsrh", "-0.1,0,0"], "--accel-vrw-mpsrh: must not be negative"),
        (["--gyro-arw-dprh", "x,1,1"], "--gyro-arw-dprh: expected numbers separated by commas"),
        (["--seed", "-1"], "--seed"),
        (["--name", "../up"], "may hold only letters"),
    ],
)
def test_corrupt_bad_flags_exit_2_with_one_line(tmp_path, capsys, make_run, flags, words):
    run, _ = stationary_run(make_run, tmp_path, duration_s=2.0)
    before = sorted(p.name for p in run.iterdir())
    assert cli.main(["corrupt", str(run), *flags]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err
    assert sorted(p.name for p in run.iterdir()) == before
