"""The vertical channel: the free channel's growth under an accelerometer bias against
b/omega_v^2 (cosh(omega_v t) - 1), and the baro loops against the closed forms of their
characteristic polynomials (ins_sim.vertical's docstring); altimeter bias and noise; bad input.

The stationary log is ideal from the formulas (stationary.stationary), level, so that the
bias on z3 is exactly vertical. The bias is present during the alignment too: the alignment
only normalises the mean force for the vertical (eq. 3.2), so a bias along it is invisible
there and passes whole into the vertical channel.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from ins_sim import cli
from ins_sim.constants import BARO_LOOP_TIME_S, STANDARD_GRAVITY_MPS2
from ins_sim.exceptions import InputError
from ins_sim.files import imu_log, runs, tables
from ins_sim.flight import stationary
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint
from ins_sim.nav.vertical import VERTICAL_RATE2_RADPS2, free_error_m, loop_error_m, loop_gains
from ins_sim.sensors.altimeter import Altimeter, altimeter_m
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping

MM = 1e-3
MG_MPS2 = 1e-3 * STANDARD_GRAVITY_MPS2
LAT_DEG, LON_DEG, ALT_M = 55.7, 37.6, 150.0
ALIGN_S = 180.0
START = StartPoint(LAT_DEG, LON_DEG, ALT_M)


def level_run(duration_s, accel_bias_mps2=0.0):
    log, truth = stationary.stationary(
        LAT_DEG, LON_DEG, ALT_M, -30.0, 0.0, 0.0, ALIGN_S + duration_s
    )
    errors = errors_from_mapping({"accel_bias_mps2": [0.0, 0.0, accel_bias_mps2]}, "test")
    return corrupt_log(log, errors, seed=0), truth


def height_error(log, truth, vertical, **altimeter):
    heights = altimeter_m(truth, log.t_s, Altimeter(**altimeter))
    nav = navigate(
        log, START, NavigatorConfig(align_s=ALIGN_S, vertical=vertical), altimeter_m=heights
    )
    return nav.frame["t_s"].to_numpy() - ALIGN_S, nav.frame["alt_m"].to_numpy() - ALT_M


@pytest.fixture(scope="module")
def hour_with_1mg():
    return level_run(3600.0, MG_MPS2)


def test_free_channel_diverges_as_cosh(hour_with_1mg):
    t, err = height_error(*hour_with_1mg, "free")
    expected = free_error_m(MG_MPS2, t)
    assert err[-1] > 100e3  # kilometres: ~870 km after an hour
    # Coriolis coupling with the growing climb rate and Euler's step stay below 1 %.
    assert np.abs(err - expected).max() < 0.01 * expected[-1]
    assert t[-1] == pytest.approx(3600.0, abs=0.011)


def test_baro3_keeps_the_hour_within_tens_of_metres(hour_with_1mg):
    t, err = height_error(*hour_with_1mg, "baro3")
    peak = 2.0 * MG_MPS2 * BARO_LOOP_TIME_S**2 / math.e**2  # 26.5 m at t = 2T
    assert np.abs(err).max() == pytest.approx(peak, rel=0.01)
    assert np.abs(err).max() < 50.0
    assert np.abs(err - loop_error_m("baro3", MG_MPS2, t)).max() < 0.01 * peak
    assert abs(err[-1]) < 10 * MM


def test_baro2_settles_at_b_T_squared(hour_with_1mg):
    t, err = height_error(*hour_with_1mg, "baro2")
    settled = MG_MPS2 * BARO_LOOP_TIME_S**2
    assert np.abs(err - loop_error_m("baro2", MG_MPS2, t)).max() < 0.01 * settled
    assert err[-1] == pytest.approx(settled, rel=0.01)


@pytest.mark.parametrize(
    "mode, gain", [("baro3", 1.0), ("baro2", 1.0 + VERTICAL_RATE2_RADPS2 * BARO_LOOP_TIME_S**2)]
)
def test_altimeter_bias_passes_with_the_loop_s_static_gain(mode, gain):
    # Static gain from altimeter to height: k3/(1/T)^3 = 1 for baro3,
    # k2 T^2 = 1 + omega_v^2 T^2 for baro2.
    log, truth = level_run(1800.0)
    _, err = height_error(log, truth, mode, bias_m=10.0)
    assert err[-1] == pytest.approx(10.0 * gain, abs=5 * MM)


def noise_gain(mode, time_s, dt_s):
    """Variance of the height error per unit altimeter variance: white samples of sigma are
    noise of density sigma^2 dt, through H(s) = (k1 s^2 + k2 s + k3)/(s + 1/T)^3 (baro3) or
    (k1 s + k2)/(s + 1/T)^2 (baro2), integrated over frequency."""
    k1, k2, k3 = loop_gains(mode, time_s)
    a = 1.0 / time_s

    def h2(w):
        s = 1j * w
        num = k1 * s**2 + k2 * s + k3 if mode == "baro3" else k1 * s + k2
        den = (s + a) ** 3 if mode == "baro3" else (s + a) ** 2
        return abs(num / den) ** 2

    return dt_s * 2.0 * quad(h2, 0.0, np.inf, limit=200)[0] / (2.0 * math.pi)


@pytest.mark.parametrize("mode", ["baro2", "baro3"])
def test_altimeter_noise_is_filtered_as_the_loop_predicts(mode):
    # Loop time 10 s, 3000 s after settling, 4 seeds: ~400 correlation times, scatter of the
    # variance ~5 %; tolerance 15 %.
    time_s, noise_m = 10.0, 3.0
    log, truth = level_run(3200.0)
    variances = []
    for seed in range(4):
        heights = altimeter_m(truth, log.t_s, Altimeter(noise_m=noise_m, seed=seed))
        nav = navigate(
            log,
            START,
            NavigatorConfig(align_s=ALIGN_S, vertical=mode, altimeter=Altimeter(time_s=time_s)),
            altimeter_m=heights,
        )
        err = nav.frame["alt_m"].to_numpy()[20000:] - ALT_M
        variances.append(np.mean(err**2))
    expected = noise_m**2 * noise_gain(mode, time_s, 0.01)
    assert np.mean(variances) == pytest.approx(expected, rel=0.15)
    assert np.mean(variances) < 0.1 * noise_m**2


def test_free_ignores_the_altimeter():
    log, truth = level_run(100.0, MG_MPS2)
    plain = navigate(log, START, NavigatorConfig(align_s=ALIGN_S))
    given = navigate(
        log,
        START,
        NavigatorConfig(align_s=ALIGN_S, vertical="free"),
        altimeter_m=altimeter_m(truth, log.t_s, Altimeter(bias_m=50.0)),
    )
    assert plain.frame.equals(given.frame)


def test_bad_vertical_input():
    log, truth = level_run(10.0)
    with pytest.raises(InputError, match="unknown vertical mode 'baro4'"):
        navigate(log, START, NavigatorConfig(align_s=ALIGN_S, vertical="baro4"))
    with pytest.raises(InputError, match="needs altimeter heights"):
        navigate(log, START, NavigatorConfig(align_s=ALIGN_S, vertical="baro3"))
    with pytest.raises(InputError, match="no truth row at t = 5.0000 s"):
        altimeter_m(truth[truth["t_s"] != 5.0], log.t_s, where="truth.csv")
    with pytest.raises(InputError, match=r"altimeter.noise_m: -1 m is outside \[0, 10000\] m"):
        altimeter_m(truth, log.t_s, Altimeter(noise_m=-1.0))


def test_navigate_command_with_baro3(tmp_path, capsys):
    log, truth = level_run(600.0, MG_MPS2)
    run = tmp_path / "run"
    run.mkdir()
    imu_log.write_log(run / runs.IMU_NAME, log)
    tables.write_csv(run / runs.TRUTH_NAME, truth)
    tables.write_json(
        run / runs.SETTINGS_NAME, stationary.stationary_settings(LAT_DEG, LON_DEG, ALT_M, ALIGN_S)
    )
    assert (
        cli.main(
            ["navigate", str(run), "--vertical", "baro3", "--baro-noise-m", "1", "--baro-seed", "2"]
        )
        == 0
    )
    assert "vertical baro3" in capsys.readouterr().out
    nav = tables.read_csv(run / runs.RESULT_FILES["nav"])
    assert np.abs(nav["alt_m"] - ALT_M).max() < 30.0
    assert cli.main(["navigate", str(run), "--vertical", "baro2", "--baro-noise-m", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--baro-noise-m: -1 m is outside [0, 10000] m" in err
