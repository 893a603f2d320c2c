"""``montecarlo RUN --gnss-settings``: each realization runs the matched filter on GNSS fixes
drawn from its seed. consistency.csv's averaged NEES and NIS recomputed here by a direct loop
over nav.aided.navigate_aided with the seeds docs/montecarlo.md states and this file's own
error helper (tests/filter_mc.errors_of), and the innovations' autocorrelation of summary.json
likewise; the same bytes on one worker and two; a filter told a ten times better receiver than
the one that drew the fixes reported outside its bands (the check can fail) while the matched
one is inside, and one fed Gauss-Markov errors it takes for white failing the whiteness
check; bad input one line, exit 2.

Stationary run of 60 s alignment and 40 s navigation, 1 Hz fixes, 8 realizations: at each of
the 40 times the matched NIS lies inside its 95 % band with probability 0.95, so a share
below 0.8 has a chance of about 1e-3 (binomial, were the times independent)."""

import numpy as np
import pandas as pd
import pytest
from filter_mc import errors_of

from ins_sim import cli
from ins_sim.app import gnss as gnss_app
from ins_sim.files import imu_log, runs, tables
from ins_sim.flight.gnss import simulate
from ins_sim.inputs import run as run_input
from ins_sim.nav.aided import FilterSettings, GnssNoise, navigate_aided
from ins_sim.nav.config import NavigatorConfig
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping
from ins_sim.sensors.gnss import GnssSettings

pytestmark = pytest.mark.xdist_group("filter")
ALIGN_S, NAV_S = 60.0, 40.0
N_RUNS, SEED = 8, 5
RECEIVER = GnssSettings(sigma_m=(1.5, 2.5), vel_sigma_mps=0.05)


@pytest.fixture(scope="module")
def gnss_run(tmp_path_factory, make_run):
    """A stationary run whose run.json records the receiver RECEIVER as gnss.gnss."""
    run = make_run(
        tmp_path_factory.mktemp("mcgnss") / "run", duration_s=ALIGN_S + NAV_S, align_s=ALIGN_S
    )
    gnss_app.write_gnss(run, RECEIVER, seed=3)
    return run


def _montecarlo(run, out, *more):
    args = ["montecarlo", str(run), "--runs", str(N_RUNS), "--seed", str(SEED)]
    args += ["--preset", "tactical", "--quiet", "--no-report", "--out", str(out), *more]
    return cli.main(args)


@pytest.fixture(scope="module")
def matched(gnss_run, tmp_path_factory):
    out = tmp_path_factory.mktemp("matched") / "mc"
    assert _montecarlo(gnss_run, out, "--gnss-settings", "gnss", "--workers", "1") == 0
    return out


def test_the_averaged_nees_and_nis_are_those_of_a_direct_loop(gnss_run, matched):
    table = pd.read_csv(matched / "consistency.csv")
    ideal = imu_log.read_log(gnss_run / runs.IMU_NAME)
    truth = tables.read_csv(gnss_run / runs.TRUTH_NAME)
    start = run_input.resolve(gnss_run).start
    errors = errors_from_mapping({"preset": "tactical"}, "test")
    noise = GnssNoise(sigma_h_m=1.5, sigma_v_m=2.5, vel_sigma_mps=0.05)
    t_rows = table["t_s"].to_numpy()
    nees = np.zeros((len(t_rows), 3))
    nis_sum, nis_n = np.zeros(len(t_rows)), np.zeros(len(t_rows))
    lag_sums, squares, dof = np.zeros(10), 0.0, 0.0
    for k in range(N_RUNS):
        log = corrupt_log(ideal, errors, (SEED, k))
        fixes = simulate(truth, ideal, RECEIVER, np.random.SeedSequence([SEED, k], spawn_key=(9,)))
        result = navigate_aided(
            log, start, NavigatorConfig(align_s=ALIGN_S), fixes, FilterSettings(errors, noise)
        )
        t_cov = result.sigma["t_s"].to_numpy()
        j = np.array([np.flatnonzero(np.abs(t_cov - t) < 1e-6)[-1] for t in t_rows])
        frame = result.navigation.frame
        nav = frame.iloc[[int(np.argmin(np.abs(frame["t_s"] - t))) for t in t_rows]]
        at = truth.iloc[[int(np.argmin(np.abs(truth["t_s"] - t))) for t in t_rows]]
        e = errors_of(nav.reset_index(drop=True), at.reset_index(drop=True))
        for g in range(len(t_rows)):
            P = result.covariance[j[g]]
            for b in range(3):
                s = slice(3 * b, 3 * b + 3)
                nees[g, b] += e[g, s] @ np.linalg.inv(P[s, s]) @ e[g, s] / N_RUNS
        is_gnss = (result.updates["kind"] == "gnss").to_numpy()
        gnss = result.updates[is_gnss]
        inside = []
        for t, value, white, m in zip(
            gnss["t_s"], gnss["nis"], result.innovations[is_gnss], gnss["dof"], strict=True
        ):
            g = int(np.searchsorted(t_rows, t - 1e-9))
            if 0 < g < len(t_rows):
                nis_sum[g] += value
                nis_n[g] += 1
                inside.append(white[:m])
                dof += m
        for a, w in enumerate(inside):  # each pair of updates of the grid, l apart
            squares += w @ w
            for lag in range(1, 11):
                if a + lag < len(inside):
                    lag_sums[lag - 1] += w @ inside[a + lag]
    for b, name in enumerate(("nees_position", "nees_velocity", "nees_attitude")):
        assert table[name].to_numpy() == pytest.approx(nees[:, b], rel=1e-6, abs=6e-5), name
    some = nis_n > 0
    assert some.sum() >= NAV_S - 1
    assert table["nis_gnss"].to_numpy()[some] == pytest.approx(
        nis_sum[some] / nis_n[some], rel=1e-6, abs=6e-5
    )
    assert np.isnan(table["nis_gnss"].to_numpy()[~some]).all()
    # the bands: chi^2 quantiles of N * 3 and of the updates' 6 degrees of freedom each
    from scipy.stats import chi2

    assert table["nees_low"].iloc[0] == pytest.approx(chi2.ppf(0.025, 3 * N_RUNS) / N_RUNS, 1e-4)
    assert table["nees_high"].iloc[0] == pytest.approx(chi2.ppf(0.975, 3 * N_RUNS) / N_RUNS, 1e-4)
    g = np.flatnonzero(some)[0]
    c = nis_n[g]  # the updates of the interval over all runs
    assert table["nis_high"].iloc[g] == pytest.approx(chi2.ppf(0.975, 6 * c) / c, 1e-4)
    # the innovations' autocorrelation of summary.json, pooled over runs and components
    white = tables.read_json(matched / "summary.json")["consistency"]["whiteness"]
    assert white["lags"] == list(range(1, 11))
    # (the direct loop agrees with the realizations to about 1e-8, as the NEES above)
    assert white["autocorrelation"] == pytest.approx(lag_sums / squares, rel=1e-5, abs=1e-6)
    assert white["bound"] == pytest.approx(1.96 / np.sqrt(dof), rel=1e-12)
    assert np.sum(np.abs(white["autocorrelation"]) > white["bound"]) <= 1


def test_a_filter_told_white_errors_fed_gauss_markov_ones_fails_the_whiteness_check(
    gnss_run, tmp_path, capsys
):
    """Fixes with a Gauss-Markov error (tau 100 s, as large as the white part) the filter
    takes for white noise of the same total sigma: successive innovations share it, so their
    autocorrelation lies beyond its bound at every lag, while the matched one's does not."""
    markov = GnssSettings(
        sigma_m=(1.0, 1.6), vel_sigma_mps=0.05, markov_sigma_m=(1.0, 1.6), markov_tau_s=100.0
    )
    gnss_app.write_gnss(gnss_run, markov, seed=4, name="markov")
    out = tmp_path / "markov"
    args = ["--gnss-settings", "markov", "--gnss-sigma-m", "1.41,2.26", "--workers", "1"]
    assert _montecarlo(gnss_run, out, *args) == 0
    white = tables.read_json(out / "summary.json")["consistency"]["whiteness"]
    # every lag beyond its 95 % bound (the velocities' white innovations dilute the pooled
    # value: 0.09-0.16 measured against 0.045); a white series has each one there at 2.5 %
    assert all(rho > white["bound"] for rho in white["autocorrelation"]), white
    printed = capsys.readouterr().out
    assert "innovations' autocorrelation at lags 1-10: largest" in printed
    assert "of 10 outside" in printed


def test_same_bytes_on_one_worker_and_two(gnss_run, matched, tmp_path):
    out = tmp_path / "two"
    assert _montecarlo(gnss_run, out, "--gnss-settings", "gnss", "--workers", "2") == 0
    for name in ("consistency.csv", "stats.csv", "runs.parquet", "summary.json"):
        assert (out / name).read_bytes() == (matched / name).read_bytes(), name


def _shares(out):
    return tables.read_json(out / "summary.json")["consistency"]["share_inside"]


def test_a_filter_told_a_ten_times_better_receiver_is_outside_its_bands(
    gnss_run, matched, tmp_path, capsys
):
    good = _shares(matched)
    assert good["nis_gnss"] >= 0.8
    out = tmp_path / "mismatched"
    args = ["--gnss-settings", "gnss", "--gnss-sigma-m", "0.15,0.25", "--workers", "1"]
    assert _montecarlo(gnss_run, out, *args) == 0
    bad = _shares(out)
    assert bad["nis_gnss"] <= 0.1
    assert bad["nees_position"] <= 0.1
    # outside above the band (the filter trusts the fixes too much), where the matched one
    # never is (at rest it lies below: docs/montecarlo.md)
    table = pd.read_csv(out / "consistency.csv")
    assert (table["nees_position"] > table["nees_high"]).mean() >= 0.9
    good_table = pd.read_csv(matched / "consistency.csv")
    assert not (good_table["nees_position"] > good_table["nees_high"]).any()
    # the shares the command prints are those of consistency.csv counted here
    inside = (table["nees_position"] >= table["nees_low"]) & (
        table["nees_position"] <= table["nees_high"]
    )
    assert bad["nees_position"] == pytest.approx(inside.mean())
    assert f"averaged nees position [{table['nees_low'][0]:.3f}" in capsys.readouterr().out


def test_settings_the_same_in_every_run_are_named(matched, gnss_run, tmp_path, capsys):
    """The preset's scale factors and misalignments are settings every realization applies
    as they are: summary.json and the printed lines name them; without them, nothing."""
    fixed = tables.read_json(matched / "summary.json")["consistency"]["same_in_every_run"]
    assert fixed == [
        "gyro_scale_factor_ppm",
        "gyro_misalignment_rad",
        "accel_scale_factor_ppm",
        "accel_misalignment_rad",
    ]
    zero = ["--gyro-scale-factor-ppm", "0,0,0", "--accel-scale-factor-ppm", "0,0,0"]
    zero += ["--gyro-misalignment-rad", ",".join(["0"] * 9)]
    zero += ["--accel-misalignment-rad", ",".join(["0"] * 9)]
    out = tmp_path / "random"
    assert _montecarlo(gnss_run, out, "--gnss-settings", "gnss", "--workers", "1", *zero) == 0
    printed = capsys.readouterr().out
    assert tables.read_json(out / "summary.json")["consistency"]["same_in_every_run"] == []
    assert "the same in every run" not in printed
    assert _montecarlo(gnss_run, tmp_path / "fixed", "--gnss-settings", "gnss") == 0
    note = [line for line in capsys.readouterr().out.splitlines() if "every run" in line]
    assert note and note[0].startswith("note: gyro_scale_factor_ppm, gyro_misalignment_rad"), note


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--gnss-settings", "nosuch"], "--gnss-settings: run.json records no GNSS settings"),
        (["--gnss-sigma-m", "1,2"], "--gnss-sigma-m: the filter's GNSS sigmas need"),
        (["--gnss-settings", "--gnss-sigma-m", "1"], "--gnss-sigma-m"),
        (["--gnss-settings", "--gnss-vel-sigma-mps", "0"], "--gnss-vel-sigma-mps"),
    ],
)
def test_bad_input_is_one_line(gnss_run, tmp_path, capsys, flags, message):
    assert _montecarlo(gnss_run, tmp_path / "bad", *flags, "--workers", "1") == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1, err
    assert not (tmp_path / "bad").exists()
