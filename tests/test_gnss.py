"""GNSS fixes made from a flight (ins_sim/flight/gnss.py, ins_sim/sensors/gnss.py, the ``gnss``
command and the GNSS file's reader): without errors they are the truth, moved by the lever
arm along the attitude (checked with the tests' own attitude matrix) and moving as the
derivative of their positions; the errors have the laws the settings give (white, Gauss-Markov
autocorrelation, outliers, outages); the file and run.json are what the command, ``fly`` and
the reader agree on."""

import math

import numpy as np
import pandas as pd
import pytest
from flights import flown
from synth import turns

from ins_sim.exceptions import InputError
from ins_sim.files import imu_log, runs, tables
from ins_sim.files.gnss_file import read_gnss
from ins_sim.flight.gnss import position_errors_enu_m, simulate
from ins_sim.nav.earth import position_errors_m
from ins_sim.sensors.gnss import GnssSettings, settings_from_mapping

TAKEOFF = pytest.mark.xdist_group("takeoff")
QUIET = dict(sigma_m=(0.0, 0.0), vel_sigma_mps=0.0)
"""A receiver without errors."""
MM = 1e-3


def flight_of(name="takeoff"):
    _, run_dir = flown(name)
    truth = tables.read_csv(run_dir / runs.TRUTH_NAME, extra=())
    return run_dir, truth, imu_log.read_log(run_dir / runs.IMU_NAME)


def enu_between(a, b):
    """(n, 3) East, North, Up metres of the positions of table b from those of table a."""
    north, east, up = position_errors_m(
        a["lat_deg"].to_numpy(),
        a["lon_deg"].to_numpy(),
        a["alt_m"].to_numpy(),
        b["lat_deg"].to_numpy(),
        b["lon_deg"].to_numpy(),
        b["alt_m"].to_numpy(),
    )
    return np.column_stack([east, north, up])


@TAKEOFF
def test_fixes_without_errors_are_the_truth_at_its_samples():
    _, truth, log = flight_of()
    fixes = simulate(truth, log, GnssSettings(rate_hz=100.0, **QUIET), 0)
    assert len(fixes) == len(truth)
    columns = ["t_s", "lat_deg", "lon_deg", "alt_m", "v_east_mps", "v_north_mps", "v_up_mps"]
    np.testing.assert_allclose(
        fixes[columns].to_numpy(), truth[columns].to_numpy(), rtol=0, atol=1e-9
    )


@TAKEOFF
def test_the_antenna_is_the_lever_arm_away_along_the_attitude():
    """The antenna's offset from the IMU, in geographic axes, is L^T l with L the tests' own
    product of three turns (synth.turns, eq. 2.2)."""
    _, truth, log = flight_of()
    arm = np.array([0.5, 3.0, -1.2])
    fixes = simulate(truth, log, GnssSettings(rate_hz=100.0, lever_arm_m=tuple(arm), **QUIET), 0)
    offsets = enu_between(truth, fixes)
    angles = np.radians(truth[["psi_deg", "theta_deg", "gamma_deg"]].to_numpy())
    for k in range(0, len(truth), 997):
        assert offsets[k] == pytest.approx(turns(*angles[k]).T @ arm, abs=MM)
    assert np.linalg.norm(offsets, axis=1) == pytest.approx(np.linalg.norm(arm), abs=MM)


@TAKEOFF
def test_the_antenna_moves_as_the_derivative_of_its_position():
    """With a 10 m lever arm, the antenna's velocity differs from the IMU's by omega x l (up to
    tenths of a m/s in the take-off's rotation and turns) and equals the central difference
    of its positions to 0.02 m/s (the difference's error: jerk h^2/6 and the rate held over a
    sample, omega' dt/2 |l|)."""
    _, truth, log = flight_of()
    arm = (2.0, 10.0, 1.0)
    fixes = simulate(truth, log, GnssSettings(rate_hz=100.0, lever_arm_m=arm, **QUIET), 0)
    velocity = fixes[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy()
    step = enu_between(fixes.iloc[:-2], fixes.iloc[2:].reset_index(drop=True))
    dt = (fixes["t_s"].to_numpy()[2:] - fixes["t_s"].to_numpy()[:-2])[:, None]
    difference = step / dt
    flying = slice(1, -1)
    lever_term = (
        velocity[flying] - truth[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy()[flying]
    )
    assert np.abs(lever_term).max() > 0.2
    assert np.abs(difference - velocity[flying]).max() < 0.02


@TAKEOFF
def test_fixes_between_samples_follow_the_flight():
    """At 3 Hz most fixes fall between samples; each lies within a_max dt^2 / 8 (0.4 mm at
    30 m/s^2) of the straight line between the two samples around it."""
    _, truth, log = flight_of()
    fixes = simulate(truth, log, GnssSettings(rate_hz=3.0, **QUIET), 0)
    t = truth["t_s"].to_numpy()
    between = fixes[~np.isin(tables.time_keys(fixes["t_s"]), tables.time_keys(t))]
    assert len(between) > 0.6 * len(fixes)
    line = pd.DataFrame(
        {c: np.interp(between["t_s"], t, truth[c]) for c in ("lat_deg", "lon_deg", "alt_m")}
    )
    assert np.abs(enu_between(line, between.reset_index(drop=True))).max() < MM


@TAKEOFF
def test_a_late_fix_describes_the_antenna_a_latency_earlier():
    _, truth, log = flight_of()
    prompt = simulate(truth, log, GnssSettings(rate_hz=4.0, **QUIET), 0)
    late = simulate(truth, log, GnssSettings(rate_hz=4.0, latency_s=0.25, **QUIET), 0)
    assert late["t_s"].iloc[0] == pytest.approx(prompt["t_s"].iloc[1])
    shown = late.drop(columns="t_s").to_numpy()
    assert np.array_equal(shown, prompt.drop(columns="t_s").to_numpy()[: len(shown)])


def rest(make_run, tmp_path, duration_s):
    run = make_run(tmp_path / "rest", duration_s=duration_s)
    truth = tables.read_csv(run / runs.TRUTH_NAME, extra=())
    return run, truth, imu_log.read_log(run / runs.IMU_NAME)


def test_white_errors_have_their_sigmas(make_run, tmp_path):
    """At rest for an hour at 1 Hz: 3600 fixes, the sample sigma of each axis within 5 % (its
    standard error is 1.2 %) and the means within 4 standard errors."""
    _, truth, log = rest(make_run, tmp_path, 3600.0)
    settings = GnssSettings(sigma_m=(2.0, 5.0), vel_sigma_mps=0.1)
    noisy = simulate(truth, log, settings, 3)
    clean = simulate(truth, log, GnssSettings(**QUIET), 3)
    err = enu_between(clean, noisy)
    n = len(err)
    for k, sigma in enumerate((2.0, 2.0, 5.0)):
        assert np.std(err[:, k]) == pytest.approx(sigma, rel=0.05)
        assert abs(np.mean(err[:, k])) < 4 * sigma / math.sqrt(n)
    dv = (noisy - clean)[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy()
    assert np.std(dv, axis=0) == pytest.approx([0.1] * 3, rel=0.05)


def test_gauss_markov_errors_decorrelate_with_their_time():
    """A first-order Gauss-Markov error has variance sigma^2 and autocorrelation
    exp(-lag/tau) (its standard error about 1/sqrt(n) for n >> tau)."""
    settings = GnssSettings(sigma_m=(0.0, 0.0), markov_sigma_m=(3.0, 5.0), markov_tau_s=50.0)
    rngs = [np.random.Generator(np.random.PCG64(s)) for s in np.random.SeedSequence(9).spawn(5)]
    err = position_errors_enu_m(settings, 200_000, 1.0, rngs)
    for k, sigma in enumerate((3.0, 3.0, 5.0)):
        x = err[:, k]
        assert np.var(x) == pytest.approx(sigma**2, rel=0.05)
        for lag in (1, 25, 50):
            rho = np.corrcoef(x[:-lag], x[lag:])[0, 1]
            assert rho == pytest.approx(math.exp(-lag / 50.0), abs=0.03)


def test_outliers_are_as_frequent_and_as_large_as_set(make_run, tmp_path):
    _, truth, log = rest(make_run, tmp_path, 2000.0)
    with_outliers = simulate(truth, log, GnssSettings(outlier_rate=0.05, outlier_m=40.0), 5)
    without = simulate(truth, log, GnssSettings(), 5)
    moved = np.linalg.norm(enu_between(without, with_outliers), axis=1)
    hit = moved > 1e-6
    n = len(moved)
    assert abs(hit.sum() - 0.05 * n) < 4 * math.sqrt(0.05 * 0.95 * n)
    assert moved[hit] == pytest.approx(40.0, abs=1e-4)
    velocity = ["v_east_mps", "v_north_mps", "v_up_mps"]
    assert with_outliers[velocity].equals(without[velocity])  # its own streams


def test_outages_leave_no_fix_and_the_rest_as_it_was(make_run, tmp_path):
    _, truth, log = rest(make_run, tmp_path, 600.0)
    settings = GnssSettings(sigma_m=(1.0, 1.0), outages=((100.0, 60.0), (300.5, 10.0)))
    cut = simulate(truth, log, settings, 2)
    whole = simulate(truth, log, GnssSettings(sigma_m=(1.0, 1.0)), 2)
    since = cut["t_s"].to_numpy() - log.t_s[0]
    assert not (((since >= 100.0) & (since < 160.0)) | ((since >= 300.5) & (since < 310.5))).any()
    assert len(cut) == len(whole) - 60 - 10
    kept = whole[np.isin(whole["t_s"], cut["t_s"])].reset_index(drop=True)
    assert kept.equals(cut)


def test_the_command_writes_the_file_and_records_the_settings(make_run, tmp_path, run_cli):
    run = make_run(tmp_path / "rest", duration_s=400.0)
    status, out, _ = run_cli(
        "gnss", run, "--name", "arm", "--lever-arm-m", "0,2,1", "--outage", "200:50", "--seed", "4"
    )
    assert status == 0 and "wrote" in out and "gnss-arm.csv" in out
    entry = tables.read_json(run / runs.SETTINGS_NAME)["gnss"]["arm"]
    settings = settings_from_mapping(entry["settings"], "run.json")
    assert entry["file"] == "gnss-arm.csv" and entry["seed"] == 4
    assert settings == GnssSettings(lever_arm_m=(0.0, 2.0, 1.0), outages=((200.0, 50.0),))
    truth = tables.read_csv(run / runs.TRUTH_NAME, extra=())
    expected = simulate(truth, imu_log.read_log(run / runs.IMU_NAME), settings, 4)
    from ins_sim.flight.gnss import DECIMALS

    assert (run / "gnss-arm.csv").read_bytes() == tables.format_csv(expected, DECIMALS)
    assert read_gnss(run / "gnss-arm.csv").equals(pd.read_csv(run / "gnss-arm.csv"))
    assert run_cli("gnss", run)[0] == 0
    assert set(tables.read_json(run / runs.SETTINGS_NAME)["gnss"]) == {"arm", "gnss"}
    assert (run / "gnss.csv").is_file()


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--sigma-m", "1"], "--sigma-m: sigma_m: expected 2 numbers"),
        (["--rate-hz", "0"], "--rate-hz: expected a positive rate"),
        (["--rate-hz", "400"], "--rate-hz: 400 Hz is outside [0, 100] Hz"),
        (["--outage", "30"], "--outage: expected START_S:DURATION_S"),
        (["--outage", "30:-1"], "--outage: outage duration: -1 s is outside"),
        (["--markov-sigma-m", "1,1"], "--markov-tau-s: a Gauss-Markov error needs"),
        (["--lever-arm-m", "1e300,0,0"], "--lever-arm-m: 1e+300 m is outside [-100, 100] m"),
        (["--outlier-rate", "2"], "--outlier-rate: 2 probability is outside [0, 1]"),
        (["--name", "../up"], "may hold only letters"),
    ],
)
def test_bad_flags_are_one_line_and_write_nothing(make_run, tmp_path, run_cli, flags, words):
    run = make_run(tmp_path / "rest", duration_s=200.0)
    before = {p.name: p.read_bytes() for p in run.iterdir()}
    status, _, err = run_cli("gnss", run, *flags)
    assert status == 2 and err.count("\n") == 1 and words in err, err
    assert {p.name: p.read_bytes() for p in run.iterdir()} == before


def test_the_reader_names_the_line_of_a_bad_row(tmp_path):
    path = tmp_path / "fixes.csv"
    good = "t_s,lat_deg,lon_deg,alt_m\n0.0,55.7,37.6,150.0\n1.0,55.7,37.6,150.0\n"
    cases = {
        "t_s,lat_deg,lon_deg\n0.0,55.7,37.6\n": "missing column(s) alt_m",
        good + "2.0,55.7,x,150.0\n": f"{path}:4: column lon_deg is not a number",
        good + "0.5,55.7,37.6,150.0\n": f"{path}:4: time t_s does not increase",
        good.replace("alt_m\n", "alt_m,v_east_mps\n").replace("150.0\n", "150.0,1.0\n"): (
            "velocity columns come as all three"
        ),
        good.replace("alt_m\n", "alt_m,sigma_h_m\n").replace("150.0\n", "150.0,0\n"): (
            f"{path}:2: column sigma_h_m is 0; expected a sigma in (0, 10000]"
        ),
        good + "2.0,95.0,37.6,150.0\n": f"{path}:4: column lat_deg is 95",
    }
    for text, words in cases.items():
        path.write_text(text)
        with pytest.raises(InputError) as info:
            read_gnss(path)
        assert words in str(info.value), (text, str(info.value))
    path.write_text(good.replace("alt_m\n", "alt_m,note\n").replace("150.0\n", "150.0,ok\n"))
    assert list(read_gnss(path).columns) == ["t_s", "lat_deg", "lon_deg", "alt_m"]


@pytest.mark.slow
def test_a_scenario_s_gnss_block_is_written_by_fly_as_gnss_writes_it(tmp_path, run_cli):
    """fly writes gnss-NAME.csv for each entry of a scenario's gnss block, drawn with the
    scenario's seed from the truth and log as written: the gnss command on the run gives the
    same bytes."""
    text = (runs_root() / "scenarios" / "takeoff.yaml").read_text()
    block = (
        "gnss:\n  arm:\n    rate_hz: 5\n    lever_arm_m: [0.0, 4.0, 1.0]\n"
        "    outages: [[200, 30]]\n"
    )
    scenario = tmp_path / "takeoff-gnss.yaml"
    scenario.write_text(text.replace("phases:\n", block + "phases:\n", 1))
    out = tmp_path / "run"
    assert run_cli("fly", scenario, "--duration-s", "40", "--out", out, "--quiet")[0] == 0
    flown_bytes = (out / "gnss-arm.csv").read_bytes()
    entry = tables.read_json(out / runs.SETTINGS_NAME)["gnss"]["arm"]
    assert entry["seed"] == 1 and entry["settings"]["rate_hz"] == 5
    status, _, err = run_cli(
        "gnss",
        out,
        "--name",
        "again",
        "--rate-hz",
        "5",
        "--lever-arm-m",
        "0,4,1",
        "--outage",
        "200:30",
        "--seed",
        "1",
    )
    assert status == 0, err
    assert (out / "gnss-again.csv").read_bytes() == flown_bytes


def runs_root():
    from pathlib import Path

    return Path(__file__).resolve().parent.parent
