"""``navigate --gnss`` end to end on a stationary run with 1 Hz fixes and the tactical log: the
files beside nav-NAME.csv and their columns (docs/formats.md), the share of time inside 3
sigma that navigate prints and summary.json records counted again here from errors-NAME.csv
and filter-NAME.csv with pandas, a filter told a better IMU than the log's failing that check,
the Python call giving what the files hold, and the same bytes from the same inputs."""

import json
import shutil

import numpy as np
import pandas as pd
import pytest

from ins_sim.app import corrupt as corrupt_app
from ins_sim.app import gnss as gnss_app
from ins_sim.app.aided_result import UPDATE_COLUMNS
from ins_sim.sensors.error_model import errors_from_mapping
from ins_sim.sensors.gnss import GnssSettings
from ins_sim.sensors.presets import PRESETS

SIGMA_COLUMNS = [
    "sigma_north_m",
    "sigma_east_m",
    "sigma_up_m",
    "sigma_v_east_mps",
    "sigma_v_north_mps",
    "sigma_v_up_mps",
    "sigma_psi_arcmin",
    "sigma_theta_arcmin",
    "sigma_gamma_arcmin",
]
"""docs/formats.md's sigma columns, written out here rather than taken from the code."""


@pytest.fixture(scope="module")
def aided_dir(tmp_path_factory, make_run):
    """A stationary run (180 s alignment, 60 s of navigation) with gnss.csv and imu-tactical.txt."""
    run = make_run(tmp_path_factory.mktemp("e2e") / "run", duration_s=240.0)
    gnss_app.write_gnss(run, GnssSettings(sigma_m=(1.0, 2.0), vel_sigma_mps=0.05), seed=2)
    corrupt_app.run(
        run, errors=errors_from_mapping({"preset": "tactical"}, "test"), seed=1, preset="tactical"
    )
    return run


def _navigate(run_cli, run, name, *more):
    status, out, err = run_cli(
        "navigate", run, "--imu", "imu-tactical.txt", "--gnss", "gnss", "--name", name, *more
    )
    assert status == 0, err
    return out


def share_by_hand(errors, sigma, column):
    """|error| <= 3 sigma over the times both tables hold, the last sigma row of a time."""
    s = sigma.assign(key=(sigma["t_s"] * 1e4).round().astype(np.int64))
    s = s.drop_duplicates("key", keep="last")
    e = errors.assign(key=(errors["t_s"] * 1e4).round().astype(np.int64))
    both = e.merge(s, on="key", suffixes=("", "_grid"))
    return float((both[column].abs() <= 3.0 * both["sigma_" + column]).mean())


@pytest.mark.slow
def test_the_filter_s_files_their_columns_and_shares(aided_dir, run_cli):
    out = _navigate(run_cli, aided_dir, "aided", "--smooth")
    names = {p.name for p in aided_dir.iterdir()}
    for name in (
        "nav-aided.csv",
        "filter-aided.csv",
        "updates-aided.csv",
        "nav-aided-smoothed.csv",
        "filter-aided-smoothed.csv",
        "errors-aided.csv",
        "summary-aided.json",
        "report-aided.html",
        "result-aided.json",
    ):
        assert name in names, name
    sigma = pd.read_csv(aided_dir / "filter-aided.csv")
    assert list(sigma.columns[:10]) == ["t_s", *SIGMA_COLUMNS]
    assert (sigma[SIGMA_COLUMNS] > 0).all().all()
    assert list(pd.read_csv(aided_dir / "filter-aided-smoothed.csv").columns[:10]) == [
        "t_s",
        *SIGMA_COLUMNS,
    ]
    nav = pd.read_csv(aided_dir / "nav-aided.csv")
    assert list(pd.read_csv(aided_dir / "nav-aided-smoothed.csv").columns) == list(nav.columns)
    updates = pd.read_csv(aided_dir / "updates-aided.csv")
    assert list(updates.columns) == list(UPDATE_COLUMNS)
    assert set(updates["gated"].unique()) <= {0, 1}
    fixes = pd.read_csv(aided_dir / "gnss.csv")
    gnss_rows = updates[updates["kind"].astype(str).str.contains("gnss")]
    assert 0 < len(gnss_rows) <= len(fixes)
    errors = pd.read_csv(aided_dir / "errors-aided.csv")
    summary = json.loads((aided_dir / "summary-aided.json").read_text())
    shares = summary["aided"]["inside_3sigma"]
    for column in ("north_m", "east_m", "up_m", "v_east_mps", "psi_arcmin", "gamma_arcmin"):
        assert shares[column] == pytest.approx(share_by_hand(errors, sigma, column), abs=1e-12)
        assert f"{column.rsplit('_', 1)[0]} {100.0 * shares[column]:.1f} %" in out
    manifest = json.loads((aided_dir / "result-aided.json").read_text())
    assert manifest["aided"]["gnss_sigma_m"] == [1.0, 2.0]
    assert manifest["aided"]["imu_model"] == "run.json sensor_errors.tactical"
    assert "filter-aided.csv" in manifest["files"]
    assert "Aided navigation" in (aided_dir / "report-aided.html").read_text()


def test_same_inputs_give_the_same_bytes(aided_dir, tmp_path, run_cli):
    copy = tmp_path / "copy"
    shutil.copytree(aided_dir, copy)
    for run in (aided_dir, copy):
        _navigate(run_cli, run, "same", "--smooth", "--no-report")
    for name in ("nav", "filter", "updates", "errors", "summary", "result"):
        for path in aided_dir.glob(f"{name}-same*"):
            assert path.read_bytes() == (copy / path.name).read_bytes(), path.name


def test_a_filter_told_a_better_imu_than_the_log_s_fails_the_share_check(
    aided_dir, run_cli, tmp_path
):
    """The check can fail: the tactical log navigated by a filter told every error of the
    tactical preset is 100 times smaller leaves its 3 sigma bands, where the matched filter
    does not."""
    better = tmp_path / "better.yaml"
    better.write_text(
        "".join(
            f"{key}: {json.dumps((np.asarray(value) / 100.0).tolist())}\n"
            for key, value in PRESETS["tactical"]["errors"].items()
        )
    )
    shares, notes = {}, {}
    for name, more in (("matched", ()), ("told_better", ("--imu-model", str(better)))):
        out = _navigate(run_cli, aided_dir, name, "--no-report", *more)
        notes[name] = {
            named
            for line in out.splitlines()
            if line.startswith("note: under 90 % of the time inside 3 sigma (")
            for named in line.split("(", 1)[1].split(")", 1)[0].split(", ")
        }
        errors = pd.read_csv(aided_dir / f"errors-{name}.csv")
        sigma = pd.read_csv(aided_dir / f"filter-{name}.csv")
        shares[name] = {c: share_by_hand(errors, sigma, c) for c in ("up_m", "v_up_mps")}
    assert min(shares["matched"].values()) >= 0.99, shares
    assert max(shares["told_better"].values()) < 0.5, shares
    assert {"filter up", "filter v_up"} <= notes["told_better"], notes
    assert not {"filter up", "filter v_up"} & notes["matched"], notes


def test_the_python_call_gives_what_the_files_hold(aided_dir, run_cli):
    import ins_sim

    _navigate(run_cli, aided_dir, "cli", "--no-report")
    result = ins_sim.navigate(aided_dir, imu="imu-tactical.txt", gnss="gnss", imu_model="tactical")
    assert result.navigation.config.method.label == "precise"
    written = pd.read_csv(aided_dir / "filter-cli.csv")  # the run.json record is the preset
    sigma = result.aided.filtered.sigma
    np.testing.assert_allclose(
        sigma[SIGMA_COLUMNS].to_numpy(), written[SIGMA_COLUMNS].to_numpy(), rtol=0, atol=1e-4
    )
    errors = result.errors.reset_index()
    for column, share in result.aided.shares.items():
        assert share == share_by_hand(errors, sigma, column)


def test_a_baro_mode_adds_the_altimeter_updates_and_its_bias(aided_dir, run_cli):
    _navigate(
        run_cli, aided_dir, "baro", "--no-report", "--vertical", "baro2", "--baro-noise-m", "1"
    )
    updates = pd.read_csv(aided_dir / "updates-baro.csv")
    altimeter = updates.loc[updates["kind"] == "altimeter", "t_s"]
    grid = pd.read_csv(aided_dir / "filter-baro.csv")
    assert {"altimeter_bias_m", "sigma_altimeter_bias_m"} <= set(grid.columns)
    # at the grid's points over the 60 s navigated (docs/filter.md), none in the alignment
    assert 55 <= len(altimeter) <= 62 and altimeter.min() >= 180.0
    assert set(altimeter.round(4)) <= set(grid["t_s"].round(4))


def test_per_row_sigmas_reach_the_filter_over_the_flags(aided_dir, tmp_path, run_cli):
    """docs/formats.md: a fixes file's sigma_h_m, sigma_v_m and sigma_vel_mps columns override
    the flags. The run's fixes with per-row sigmas of 7 m, 9 m and 0.3 m/s, navigated with
    flags that say 1, 2 and 0.05, give the filter of the plain fixes told 7, 9 and 0.3 by
    flags: the same trajectory and sigmas to the last digit (and not those of 1, 2, 0.05)."""
    fixes = pd.read_csv(aided_dir / "gnss.csv")
    own = fixes.assign(sigma_h_m=7.0, sigma_v_m=9.0, sigma_vel_mps=0.3)
    path = tmp_path / "rows.csv"
    own.to_csv(path, index=False)
    plain = tmp_path / "plain.csv"
    fixes.to_csv(plain, index=False)
    common = ("--imu", "imu-tactical.txt", "--no-report", "--out")
    for name, gnss, sigma, vel in (
        ("rows", path, "1,2", "0.05"),
        ("flags", plain, "7,9", "0.3"),
        ("told", plain, "1,2", "0.05"),
    ):
        args = ("navigate", aided_dir, *common, tmp_path / name, "--name", name, "--gnss", gnss)
        status, _, err = run_cli(*args, "--gnss-sigma-m", sigma, "--gnss-vel-sigma-mps", vel)
        assert status == 0, err
    for table in ("nav", "filter"):
        rows = (tmp_path / "rows" / f"{table}-rows.csv").read_bytes()
        assert rows == (tmp_path / "flags" / f"{table}-flags.csv").read_bytes(), table
        assert rows != (tmp_path / "told" / f"{table}-told.csv").read_bytes(), table
