"""Issue 21, kind 6: checks at the door. A value the next command would refuse (or that would
never end, or overflow) is refused where it is given, with its range and unit, in one line and
exit status 2 (README: "bad input ... one line"); and a log with one error-free channel is
analysed rather than failing in linear algebra."""

import json
from pathlib import Path

import numpy as np
import pytest

from ins_sim.exceptions import InputError
from ins_sim.files import imu_log
from ins_sim.flight.scenario import load_scenario
from ins_sim.practicum.criteria import load_criteria

ROOT = Path(__file__).resolve().parent.parent


def one_line(err, *words):
    assert err.count("\n") == 1 and err.startswith("ins_sim: "), err
    for word in words:
        assert word in err, (word, err)


@pytest.fixture
def rest(tmp_path, make_run):
    return make_run(tmp_path / "rest")


def test_corrupt_refuses_errors_that_make_an_unreadable_log(rest, run_cli):
    """1000 m/s^2 of bias on z3 plus gravity's 9.8: beyond the 50 g that read_log accepts."""
    before = sorted(p.name for p in rest.iterdir())
    status, _, err = run_cli("corrupt", rest, "--accel-bias-mps2", "0,0,1000", "--name", "big")
    assert status == 2
    limit = imu_log.MAX_SPECIFIC_FORCE_MPS2
    one_line(err, "specific force 1009.8", f"at most {limit:g} m/s^2", "nothing written")
    assert sorted(p.name for p in rest.iterdir()) == before
    # just inside the limit: written, and read back by the reader that sets the limit
    inside = limit - 9.81 - 1.0
    assert run_cli("corrupt", rest, "--accel-bias-mps2", f"0,0,{inside}", "--name", "ok")[0] == 0
    log = imu_log.read_log(rest / "imu-ok.txt")
    assert np.abs(log.f_mps2[:, 2]).max() < limit


@pytest.mark.parametrize(
    "old, new, words",
    [
        ("lever_arm_m: [0.0, 0.0, 0.0]", "lever_arm_m: [1.0e+300, 0, 0]", "at most 100 m on each"),
        ("settle_s: 30", "settle_s: 1e12", "settle_s"),
        ("align_s: 180", "align_s: 1.0e+308", "align_s"),
    ],
)
def test_a_scenario_value_that_never_ends_is_refused(tmp_path, old, new, words):
    text = (ROOT / "scenarios" / "takeoff.yaml").read_text()
    assert old in text
    path = tmp_path / "s.yaml"
    path.write_text(text.replace(old, new))
    with pytest.raises(InputError) as caught:
        load_scenario(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: key ") and words in message and "\n" not in message


@pytest.mark.parametrize(
    "old, new", [("factor: 2.0", "factor: 1.0e+308"), ("margin_m: 20.0", "margin_m: 1.0e+300")]
)
def test_criteria_bounds_stay_finite(tmp_path, old, new):
    text = (ROOT / "ins_sim" / "practicum" / "criteria.yaml").read_text()
    path = tmp_path / "c.yaml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(InputError, match=r"key horizontal_end\.(factor|margin_m)"):
        load_criteria(path)


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--duration-s", "-5"], "--duration-s"),
        (["--heading-step-deg", "nan"], "--heading-step-deg"),
        (["--students", "501"], "--students"),
    ],
)
def test_class_flags_are_checked_before_any_flight(tmp_path, run_cli, flags, words):
    out = tmp_path / "class"
    status, _, err = run_cli("class", "c172p-circuit", "--students", "2", *flags, "--out", out)
    assert status == 2 and not out.exists()
    one_line(err, words)


def test_allan_of_a_log_with_error_free_channels_fits_nothing_there(tmp_path, make_run, run_cli):
    """The README's vbias log: a constant bias on z3 and nothing else, so every channel reads
    a constant; their Allan deviations are zero and the fit detects no term there."""
    run = make_run(tmp_path / "rest", duration_s=400.0)
    assert run_cli("corrupt", run, "--accel-bias-mps2", "0,0,0.0098", "--name", "vbias")[0] == 0
    status, _, err = run_cli("allan", run, "--imu", "vbias")
    assert status == 0, err
    fits = json.loads((run / "allan-vbias" / "allan.json").read_text())["fits"]
    assert [f["channel"] for f in fits][:3] == ["gyro z1", "gyro z2", "gyro z3"]
    for f in fits[:5]:  # the gyros and accelerometers z1, z2 read exact constants
        assert [f[k] for k in ("white_fitted", "walk_fitted", "markov_sigma_fitted")] == [None] * 3


@pytest.mark.parametrize("command", ["corrupt", "gnss", "montecarlo"])
def test_a_seed_of_thousands_of_digits_is_one_line(rest, run_cli, command):
    runs = ["--runs", "3"] if command == "montecarlo" else []
    status, _, err = run_cli(command, rest, *runs, "--seed", "7" * 5000)
    assert status == 2
    one_line(err, "--seed: expected a non-negative integer of at most 20 digits, found 5000")


@pytest.mark.parametrize(
    ("command", "flags", "words"),
    [
        (("montecarlo",), ("--runs",), "--runs: number of runs: expected a non-negative integer"),
        (("montecarlo", "--runs", "3"), ("--workers",), "--workers: expected a positive number"),
        (("montecarlo", "--runs", "3"), ("--dashboard-port",), "--dashboard-port: expected a port"),
        (("class",), ("--out", "CLASS", "--students"), "--students: expected 1 to 500 students"),
        (("navigate",), ("--vertical", "baro2", "--baro-seed"), "--baro-seed: expected a non-neg"),
    ],
)
def test_every_whole_number_flag_of_thousands_of_digits_is_one_line(
    rest, tmp_path, run_cli, command, flags, words
):
    """argparse's int refuses 5 000 digits with its usage and the whole text; each whole-number
    flag instead gives the command's own line, the value cut short."""
    name, *more = command
    flags = [str(tmp_path / "class") if f == "CLASS" else f for f in flags]
    status, _, err = run_cli(name, rest, *more, *flags, "7" * 5000)
    assert status == 2
    one_line(err, words)
    assert len(err) < 300, err


@pytest.mark.parametrize(
    "command", [("export", "--kml", "X.kml", "--nav"), ("replay", "--fgfs", "5599", "--nav")]
)
def test_a_bad_result_name_is_blamed_on_the_flag_that_gave_it(rest, tmp_path, run_cli, command):
    """export --nav and replay --nav name a navigation result: a bad one is --nav's, not the
    --name of navigate that files.runs.result_paths checks for."""
    name, *flags = command
    flags = [str(tmp_path / f) if f.endswith(".kml") else f for f in flags]
    status, _, err = run_cli(name, rest, *flags, "-1")
    assert status == 2
    one_line(err, "--nav: result name '-1' may hold only letters")
