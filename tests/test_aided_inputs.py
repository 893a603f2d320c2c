"""What aided navigation adds around its filter (inputs/aiding.py, scoring/inside_sigma.py,
report/bands.py, files/runs.py, the flags of ``navigate``): the GNSS noise and the IMU model
the filter is told, each from where the docs say (run.json's records, a preset, a YAML file,
per-row sigma columns, the flags), checked against values the test builds itself; bad input
as one line and exit 2 with nothing written; the share of time inside 3 sigma counted again
here by another route; the result files' names; the band picture's panels."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from ins_sim.app import aided_result
from ins_sim.app import corrupt as corrupt_app
from ins_sim.app import gnss as gnss_app
from ins_sim.exceptions import InputError
from ins_sim.files import runs
from ins_sim.inputs import aiding
from ins_sim.inputs import run as run_input
from ins_sim.report import bands, page
from ins_sim.scoring import inside_sigma
from ins_sim.sensors.error_model import SensorErrors
from ins_sim.sensors.gnss import GnssSettings
from ins_sim.sensors.presets import PRESETS

RECEIVER = GnssSettings(
    sigma_m=(1.5, 2.5), vel_sigma_mps=0.2, lever_arm_m=(0.1, 0.2, 0.3), latency_s=0.05
)


@pytest.fixture(scope="module")
def aided_run(tmp_path_factory, make_run):
    """A stationary run with gnss.csv (RECEIVER) and imu-tactical.txt, both recorded."""
    run = make_run(tmp_path_factory.mktemp("aided") / "run")
    gnss_app.write_gnss(run, RECEIVER, seed=3)
    corrupt_app.run(run, errors=SensorErrors(**_preset("tactical")), seed=1, preset="tactical")
    return run


def _preset(name):
    """The preset's settings as SensorErrors fields (tuples), read from the table itself."""
    return {
        k: tuple(tuple(r) for r in v) if isinstance(v[0], (list, tuple)) else tuple(v)
        for k, v in PRESETS[name]["errors"].items()
    }


def _input(run, imu="imu-tactical.txt"):
    return run_input.resolve(run, imu=imu)


def test_the_matched_filter_is_told_what_run_json_records(aided_run):
    a = aiding.resolve(_input(aided_run), "gnss")
    assert a.sigma_m == (1.5, 2.5) and a.vel_sigma_mps == 0.2
    assert a.lever_arm_m == (0.1, 0.2, 0.3) and a.latency_s == 0.05
    assert a.errors == SensorErrors(**_preset("tactical"))
    assert (
        a.gnss_source == "run.json gnss.gnss"
        and a.model_source == "run.json sensor_errors.tactical"
    )
    by_file = aiding.resolve(_input(aided_run), "gnss.csv")  # the run's file by its bare name
    assert by_file.gnss_path == aided_run / "gnss.csv" and by_file.gnss_source == a.gnss_source
    assert len(a.fixes) == len((aided_run / "gnss.csv").read_text().splitlines()) - 1


def test_flags_override_the_record_and_a_yaml_overrides_its_preset(aided_run, tmp_path):
    model = tmp_path / "model.yaml"
    model.write_text("preset: consumer\ngyro_arw_dprh: [0.5, 0.5, 0.5]\n")
    a = aiding.resolve(
        _input(aided_run), "gnss", gnss_sigma_m=(3, 4), gnss_vel_sigma_mps=0.3, imu_model=model
    )
    assert a.sigma_m == (3.0, 4.0) and a.vel_sigma_mps == 0.3
    assert a.lever_arm_m == (0.1, 0.2, 0.3)  # the record's antenna stays
    expected = {**_preset("consumer"), "gyro_arw_dprh": (0.5, 0.5, 0.5)}
    assert a.errors == SensorErrors(**expected)
    assert aiding.resolve(_input(aided_run), "gnss", imu_model="navigation").errors == SensorErrors(
        **_preset("navigation")
    )


def test_a_file_of_another_tool_gives_its_per_row_sigmas(aided_run, tmp_path):
    fixes = pd.DataFrame(
        {
            "t_s": [0.0, 1.0, 2.0],
            "lat_deg": [55.7] * 3,
            "lon_deg": [37.6] * 3,
            "alt_m": [150.0] * 3,
            "sigma_h_m": [1.0, 2.0, 4.0],
            "sigma_v_m": [3.0, 5.0, 9.0],
        }
    )
    path = tmp_path / "other.csv"
    fixes.to_csv(path, index=False)
    a = aiding.resolve(_input(aided_run), path)
    assert a.sigma_m == (2.0, 5.0)  # the medians, quoted; the rows are read row by row
    assert a.vel_sigma_mps == 0.0 and a.lever_arm_m == (0.0, 0.0, 0.0) and a.latency_s == 0.0
    fixes.drop(columns=["sigma_h_m", "sigma_v_m"]).to_csv(path, index=False)
    with pytest.raises(InputError, match="gnss_sigma_m.*no per-row sigmas"):
        aiding.resolve(_input(aided_run), path)


def _written(run):
    return sorted(p.name for p in Path(run).iterdir() if not runs.is_run_file(p.name))


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--gnss", "nosuch"], "--gnss: no GNSS fixes named 'nosuch'"),
        (["--gnss", "gnss"], "--imu-model: imu.txt is the ideal log"),
        (["--gnss", "gnss", "--imu-model", "nosuch"], "--imu-model: unknown preset 'nosuch'"),
        (["--gnss", "gnss", "--imu-model", "absent.yaml"], "absent.yaml: no such IMU model file"),
        (["--gnss", "gnss", "--imu-model", "{model}"], "model.yaml: unknown key 'gyro_arw'"),
        (["--gnss", "gnss", "--imu-model", "{broken}"], "broken.yaml:2: not readable YAML"),
        (["--gnss", "gnss", "--gnss-sigma-m", "1"], "--gnss-sigma-m: expected 2 sigmas"),
        (["--gnss", "gnss", "--baro-noise-m", "-1"], "--baro-noise-m"),
        (["--gnss", "gnss", "--gnss-sigma-m", "1,x"], "--gnss-sigma-m: expected numbers"),
        (["--gnss", "gnss", "--gnss-sigma-m", "0,2"], "--gnss-sigma-m: a sigma must be positive"),
        (
            ["--gnss", "gnss", "--gnss-vel-sigma-mps", "nan"],
            "--gnss-vel-sigma-mps: expected a number",
        ),
        (["--gnss", "gnss", "--method", "manual"], "--method: aided navigation (--gnss) runs on"),
        (["--gnss", "gnss", "--name", "a-smoothed"], "--name: result name 'a-smoothed' may not"),
        (["--gnss", "absent.csv"], "absent.csv: no such GNSS file"),
        (["--smooth"], "--smooth: is a setting of aided navigation: give --gnss too"),
        (["--imu-model", "tactical"], "--imu-model: is a setting of aided navigation"),
    ],
)
def test_bad_aided_flags_are_one_line_and_write_nothing(aided_run, tmp_path, run_cli, flags, words):
    model = tmp_path / "model.yaml"
    model.write_text("gyro_arw: [1, 1, 1]\n")
    broken = tmp_path / "broken.yaml"
    broken.write_text("preset: tactical\n  : [\n")
    flags = [f.format(model=model, broken=broken) for f in flags]
    if "--imu-model" not in flags and flags[:2] == ["--gnss", "gnss"] and "ideal" not in words:
        flags += ["--imu", "imu-tactical.txt"]
    before = _written(aided_run)
    status, out, err = run_cli("navigate", aided_run, *flags)
    assert status == 2, (out, err)
    assert len(err.strip().splitlines()) == 1 and words in err, err
    assert _written(aided_run) == before


def test_result_names_of_the_filter_s_files(tmp_path):
    paths = runs.result_paths(tmp_path, "aided")
    names = {k: p.name for k, p in paths.items()}
    assert names["filter"] == "filter-aided.csv" and names["updates"] == "updates-aided.csv"
    assert names["smoothed"] == "nav-aided-smoothed.csv"
    assert names["smoothed_filter"] == "filter-aided-smoothed.csv"
    assert runs.result_paths(tmp_path)["smoothed"].name == "nav-smoothed.csv"
    for name in ("aided", None):
        for kind in ("nav", "smoothed"):
            assert runs.result_name_of(runs.result_paths(tmp_path, name)[kind]) == name


def _grid_tables(seed=0):
    """errors.csv-like rows at 100 Hz over 30 s and a filter.csv-like sigma grid at 10 Hz
    holding each 1 Hz update time twice (before, after), with errors drawn against it."""
    rng = np.random.default_rng(seed)
    t_e = np.round(np.arange(3000) * 0.01 + 5.0, 6)
    t_grid = np.round(np.arange(300) * 0.1 + 5.0, 6)
    updates = t_grid[::10]
    t_s = np.sort(np.concatenate([t_grid, updates]), kind="stable")
    sigma = pd.DataFrame({"t_s": t_s})
    errors = pd.DataFrame({"t_s": t_e, "nav_time_s": t_e - 5.0})
    for column, sigma_column in inside_sigma.SIGMA_OF.items():
        s = 1.0 + rng.random(len(t_s))
        sigma[sigma_column] = s
        errors[column] = rng.normal(0.0, 1.6, len(t_e))
    return errors, sigma


def test_share_inside_three_sigma_counted_again_row_by_row():
    errors, sigma = _grid_tables()
    shares = inside_sigma.inside_shares(errors, sigma)
    # by hand: each distinct grid time, its last sigma row, the error row of the same time
    by_time = {}
    for i, t in enumerate(sigma["t_s"]):
        by_time[round(t * 1e4)] = i
    error_row = {round(t * 1e4): i for i, t in enumerate(errors["t_s"])}
    for column, sigma_column in inside_sigma.SIGMA_OF.items():
        inside = [
            abs(errors[column].iloc[error_row[key]]) <= 3.0 * sigma[sigma_column].iloc[row]
            for key, row in by_time.items()
            if key in error_row
        ]
        assert len(inside) == 300
        assert shares[column] == pytest.approx(sum(inside) / len(inside), abs=0)
    # errors of sigma 1.6 against bands of 3 x U(1, 2): the shares are far from 0 and 1
    assert all(0.5 < s < 0.999 for s in shares.values())


def test_outages_are_the_long_gaps_between_fixes():
    t = np.concatenate([np.arange(0.0, 50.0), np.arange(110.0, 200.0), [200.5, 260.0]])
    assert inside_sigma.outages(t) == [(49.0, 110.0), (200.5, 260.0)]


def _part(run, errors, sigma):
    """An AidedPart of a made-up filter output (sigma grid, two gated GNSS updates)."""
    updates = pd.DataFrame(
        {
            "t_s": [6.0, 7.0, 9.0, 12.0],
            "kind": ["gnss", "gnss", "zupt", "gnss"],
            "nis": [1.2, 40.0, 0.3, 35.0],
            "dof": [6, 6, 3, 6],
            "gated": [False, True, False, True],
        }
    )
    filtered = SimpleNamespace(
        sigma=sigma, biases=sigma[["t_s"]], updates=updates, smoothed=None, smoothed_sigma=None
    )
    a = aiding.resolve(_input(run), "gnss")
    shares = inside_sigma.inside_shares(errors, sigma)
    return aided_result.AidedPart(filtered, a, {}, ((10.0, 20.0),), shares)


def test_updates_counted_by_kind_and_the_rejected_fixes(aided_run):
    errors, sigma = _grid_tables()
    part = _part(aided_run, errors, sigma)
    assert part.counts() == {"gnss": {"updates": 3, "gated": 2}, "zupt": {"updates": 1, "gated": 0}}
    np.testing.assert_array_equal(part.rejected_fix_t_s(), [7.0, 12.0])
    table = part.updates_table
    assert list(table.columns) == list(aided_result.UPDATE_COLUMNS)
    assert table["gated"].dtype == bool and table["dof"].dtype == np.int64


def test_the_band_picture_shows_each_error_in_its_band(aided_run):
    errors, sigma = _grid_tables()
    part = _part(aided_run, errors, sigma)
    fig = bands.bands_figure(
        errors, sigma, part.outages, part.rejected_fix_t_s(), part.shares, "t", 3.0
    )
    axes = fig.axes
    assert len(axes) == len(bands.PANELS) == 9
    for ax, panel in zip(axes, bands.PANELS):
        share = np.mean(
            np.abs(errors[panel.column].to_numpy()[::10])
            <= 3.0
            * sigma[panel.sigma_column].to_numpy()[
                np.r_[np.diff(sigma["t_s"].to_numpy()) > 0, True]
            ]
        )
        assert f"{100 * share:.1f} %" in ax.get_title()
        band = ax.collections[0].get_paths()[0].vertices[:, 1]
        assert band.max() == pytest.approx(3.0 * sigma[panel.sigma_column].max(), rel=1e-9)
        (outage,) = ax.patches  # t_s 10 to 20 s, navigation time 5 to 15 s
        assert (outage.get_x(), outage.get_x() + outage.get_width()) == (5.0, 15.0)
        dashed = [line for line in ax.lines if line.get_linestyle() == "--"]
        assert sorted(line.get_xdata()[0] for line in dashed) == [2.0, 7.0]  # nav time
    html_a = page.aided_html(errors, part, "t")
    assert "gnss 3 (2 gated)" in html_a and "data:image/png;base64," in html_a
