"""Bad scenario files and failed flights: one-line messages, exit status 2 or 1, and no run
directory that looks complete."""

from pathlib import Path

import pytest
import yaml
from flights import SCENARIOS

from ins_sim.cli import main
from ins_sim.exceptions import InputError
from ins_sim.flight.scenario import load_scenario


def _variant(tmp_path, change, source="takeoff"):
    """scenarios/SOURCE.yaml with ``change(dict)`` applied, written to tmp_path."""
    data = yaml.safe_load((SCENARIOS / f"{source}.yaml").read_text())
    change(data)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _message(path):
    with pytest.raises(InputError) as info:
        load_scenario(path)
    text = str(info.value)
    assert text.startswith(str(path)) and "\n" not in text
    return text


def test_unknown_key_is_named_with_the_expected_ones(tmp_path):
    path = _variant(tmp_path, lambda d: d["phases"][0].update(bank=12))
    text = _message(path)
    assert "unknown key phases[0].bank" in text and "until_agl_m" in text


def test_missing_key_is_named(tmp_path):
    path = _variant(tmp_path, lambda d: d.pop("align_s"))
    assert "missing key align_s" in _message(path)
    path = _variant(tmp_path, lambda d: d["phases"][1].pop("alt_m"))
    assert "missing key phases[1].alt_m" in _message(path)


def test_wrong_unit_names_the_key_and_unit_expected(tmp_path):
    path = _variant(
        tmp_path, lambda d: d["start"].update(elevation_ft=d["start"].pop("elevation_m"))
    )
    assert "key start.elevation_ft: wrong unit; expected start.elevation_m in m" in _message(path)
    path = _variant(
        tmp_path, lambda d: d["phases"][2].update(duration_min=d["phases"][2].pop("duration_s"))
    )
    assert "key phases[2].duration_min: wrong unit; expected phases[2].duration_s in s" in _message(
        path
    )


def test_wrong_type_names_the_unit_expected(tmp_path):
    path = _variant(tmp_path, lambda d: d["start"].update(lat_deg="55 deg N"))
    assert "key start.lat_deg: expected a number in deg, found '55 deg N'" in _message(path)
    path = _variant(tmp_path, lambda d: d.update(phases={"name": "x"}))
    assert "key phases: expected a non-empty list" in _message(path)


@pytest.mark.parametrize(
    "change, expected",
    [
        (
            lambda d: d["phases"].append(
                {"name": "steep", "kind": "turn", "turn_deg": 90, "bank_deg": 30, "max_s": 100}
            ),
            "key phases[3].bank_deg: 30 deg is outside [5, 15] deg (the manual's turns)",
        ),
        (lambda d: d["phases"][1].update(alt_m=100), "key phases[1].alt_m: 100 m is outside"),
        (
            lambda d: d.update(align_s=60),
            "key align_s: 60 s is outside [180, 1e+06] s (the manual aligns for 3 minutes or more)",
        ),
        (
            lambda d: d["phases"].append(
                {"name": "none", "kind": "turn", "turn_deg": 0, "bank_deg": 10, "max_s": 100}
            ),
            "key phases[3].turn_deg: a turn of 0 deg has no target",
        ),
        (
            lambda d: d["imu"].update(rate_hz=200),
            "key imu.rate_hz: 200 Hz is outside [100, 100] Hz",
        ),
        (
            lambda d: d["phases"][1].update(throttle=0.45),
            "key phases[1].throttle: 0.45: the 737 climbs at -4.0 m/s at this thrust "
            "(737.yaml: level_throttle 0.53); expected at least 0.55 for a climb of 1 m/s",
        ),
        (
            lambda d: d["phases"][0].update(kind="loop"),
            "key phases[0].kind: 'loop' is not one of takeoff, climb",
        ),
    ],
)
def test_impossible_targets_and_settings(tmp_path, change, expected):
    assert expected in _message(_variant(tmp_path, change))


def test_a_climb_asked_faster_than_its_thrust_gives_is_said_when_read(tmp_path):
    """The 737 at 60 % thrust: 50 m/s per unit of throttle above 0.53 (aircraft/737.yaml),
    3.5 m/s; 8 m/s would take 0.53 + 8 / 50 = 0.69."""
    scenario = load_scenario(_variant(tmp_path, lambda d: d["phases"][1].update(climb_mps=8)))
    assert scenario.notes == (
        "phase 'climb to 1000 m': at throttle 0.6 the 737 climbs at about 3.5 m/s near the "
        "ground, not the climb_mps 8 m/s asked; the pilot keeps its speed and climbs at what "
        "the thrust gives (throttle 0.69 would give 8 m/s)",
    )
    assert load_scenario(SCENARIOS / "takeoff.yaml").notes == ()


def test_unknown_aircraft(tmp_path):
    path = _variant(tmp_path, lambda d: d.update(aircraft="747"))
    with pytest.raises(InputError, match=r"^747: no packaged aircraft of this name; the packaged"):
        load_scenario(path)


def test_an_unknown_scenario_name_lists_the_packaged_ones_not_a_path(run_cli):
    """``fly nosuch`` names what was typed and the packaged scenarios, not a file in the
    installation's folders."""
    status, _, err = run_cli("fly", "nosuch")
    assert status == 2 and err.startswith("ins_sim: nosuch: no packaged scenario of this name")
    assert "takeoff" in err and "/" not in err.split("(")[0]


def test_command_exits_2_on_a_bad_file(tmp_path, capsys):
    path = _variant(tmp_path, lambda d: d["phases"][0].update(bank=12))
    out = tmp_path / "run"
    assert main(["fly", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("ins_sim: ") and "phases[0].bank" in err and "\n" not in err
    assert not out.exists()


def test_failed_phase_exits_1_naming_phase_and_time_and_leaves_no_run(tmp_path, capsys):
    """A take-off given 20 s to reach 100 m cannot make it: the pilot reports the phase."""
    path = _variant(tmp_path, lambda d: d["phases"][0].update(max_s=20))
    out = tmp_path / "run"
    assert main(["fly", str(path), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    assert (
        f"ins_sim: {path}: phase 'take-off run' at t = 230.01 s: target not reached in 20 s" in err
    )
    assert sorted(Path(tmp_path).iterdir()) == [path]


def test_the_first_phase_and_only_it_is_a_takeoff(tmp_path):
    path = _variant(tmp_path, lambda d: d["phases"].pop(0))
    assert "key phases[0].kind: 'climb': the aircraft starts on the runway" in _message(path)
    path = _variant(tmp_path, lambda d: d["phases"].append(dict(d["phases"][0], name="again")))
    assert "key phases[3].kind: 'takeoff'" in _message(path)


def test_scenario_sensor_errors_are_parsed_and_named(tmp_path):
    text = (SCENARIOS / "takeoff.yaml").read_text()
    path = tmp_path / "s.yaml"
    path.write_text(text)
    scenario = load_scenario(path)
    ((name, errors, preset),) = scenario.sensor_errors
    assert (name, preset) == ("tactical", "tactical") and errors.gyro_arw_dprh == (
        0.125,
        0.125,
        0.125,
    )
    path.write_text(text.replace("preset: tactical", "preset: tactical\n    gyro_bias_dph: [1, 2]"))
    with pytest.raises(InputError, match="key sensor_errors.tactical.gyro_bias_dph"):
        load_scenario(path)
    path.write_text(text.replace("  tactical:\n", "  bad name:\n"))
    with pytest.raises(
        InputError,
        match="key sensor_errors.bad name: sensor-error name 'bad name' may hold only letters",
    ):
        load_scenario(path)


@pytest.mark.parametrize("name", ["../outside", "/abs", "", "."])
def test_scenario_name_cannot_leave_runs(tmp_path, name):
    path = _variant(tmp_path, lambda d: d.update(name=name))
    assert "it names the run directory runs/NAME" in _message(path)


def test_phase_names_stay_csv_safe(tmp_path):
    path = _variant(tmp_path, lambda d: d["phases"][0].update(name="run, then rotate"))
    assert "without commas" in _message(path)


def test_a_preset_must_be_a_name(tmp_path):
    path = _variant(tmp_path, lambda d: d.update(sensor_errors={"x": {"preset": [1]}}))
    assert "unknown preset [1]" in _message(path)


def test_negative_seed_is_refused_before_flying(tmp_path, capsys):
    assert (
        main(["fly", str(SCENARIOS / "takeoff.yaml"), "--seed", "-1", "--out", str(tmp_path / "r")])
        == 2
    )
    assert "--seed: expected a non-negative integer" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()
