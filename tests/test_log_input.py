"""The practicum log (manual section 4.2) and what ``navigate`` says about bad input: one line
naming the file and line, exit status 2, nothing written."""

import json
import math

import numpy as np
import pytest
from synth import stationary

from ins_sim.exceptions import InputError
from ins_sim.files import imu_log, tables

MANUAL_EXAMPLE = (
    "t (sec)\tw_z1 (deg/sec)\tw_z2 (deg/sec)\tw_z3 (deg/sec)\tf_z1 (m/sec^2)\tf_z2 (m/sec^2)\tf_z3 (m/sec^2)\n"  # noqa: E501 (the manual's header)
    """2.0000\t+0.002510328\t-0.000275539\t+0.003834880\t+0.001894\t-0.001865\t+9.814624
2.0100\t+0.002134865\t-0.000180881\t+0.003466454\t+0.000838\t-0.000105\t+9.816036
"""
)


def test_the_manuals_example_lines_parse(tmp_path):
    path = tmp_path / "imu.txt"
    path.write_text(MANUAL_EXAMPLE.replace("\t", "   "))  # any whitespace
    log = imu_log.read_log(path)
    np.testing.assert_array_equal(log.t_s, [2.0, 2.01])
    np.testing.assert_array_equal(log.omega_dps[0], [0.002510328, -0.000275539, 0.003834880])
    np.testing.assert_array_equal(log.f_mps2[1], [0.000838, -0.000105, 9.816036])


def test_write_then_read_keeps_every_digit_written(tmp_path):
    log, _ = stationary(55.7, 150.0, -30.0, 0.45, 0.0, 2.0)
    path = tmp_path / "imu.txt"
    imu_log.write_log(path, log)
    back = imu_log.read_log(path)
    np.testing.assert_allclose(back.omega_dps, log.omega_dps, rtol=0, atol=5e-13)
    np.testing.assert_allclose(back.f_mps2, log.f_mps2, rtol=0, atol=5e-10)
    first = path.read_text().splitlines()[1].split("\t")
    assert first[0] == "0.0000" and first[1][0] in "+-" and first[4][0] in "+-"


def independent_run(tmp_path, lines=None, lat_deg=55.7, align_s=180.0, duration_s=200.0):
    """A run directory of a log made by the tests' own formulas (synth.stationary, independent
    of the package's), with a minimal run.json and no truth; imu.txt's lines {number: text}
    replaced."""
    log, _ = stationary(lat_deg, 150.0, -30.0, 0.45, 0.0, duration_s)
    run = tmp_path / "run"
    run.mkdir()
    imu_log.write_log(run / "imu.txt", log)
    if lines is not None:
        text = (run / "imu.txt").read_text().splitlines()
        for number, line in lines.items():
            text[number - 1] = line
        (run / "imu.txt").write_text("\n".join(text) + "\n")
    (run / "run.json").write_text(
        json.dumps(
            {
                "start": {"lat_deg": lat_deg, "lon_deg": 37.6, "alt_m": 150.0},
                "align_s": align_s,
                "imu": {"rate_hz": 100.0},
            }
        )
    )
    return run


GOOD = "3.0000\t+0.001\t+0.002\t+0.003\t+0.0\t+0.0\t+9.81"


@pytest.mark.parametrize(
    "line, expected",
    [
        ("3.0000\t+0.001\t+0.002\t+0.003\t+0.0\t+0.0", "imu.txt:302: expected 7 columns"),
        (
            "3.0000\t+0.001\t+0.002\tabc\t+0.0\t+0.0\t+9.81",
            "imu.txt:302: column 4 is not a number: 'abc'",
        ),
        ("3.0000\t+0.001\tnan\t+0.003\t+0.0\t+0.0\t+9.81", "imu.txt:302: column 3 is not finite"),
        ("3.0000\t+0.001\t+0.002\t+0.003\t+0.0\t+0.0\tinf", "imu.txt:302: column 7 is not finite"),
        (
            "2.9900\t+0.001\t+0.002\t+0.003\t+0.0\t+0.0\t+9.81",
            "imu.txt:302: time 2.9900 s does not increase",
        ),
        (
            "3.0050\t+0.001\t+0.002\t+0.003\t+0.0\t+0.0\t+9.81",
            "imu.txt:302: sample interval 0.0150 s, expected 0.0100 s",
        ),
    ],
)
def test_malformed_lines_are_named(tmp_path, capsys, line, expected, run_cli):
    run = independent_run(tmp_path, {302: line})  # the sample at t = 3.00 s
    status, _out, err = run_cli("navigate", run)
    assert status == 2
    assert expected in err and err.count("\n") == 1
    assert not (run / "nav.csv").exists()


@pytest.mark.parametrize(
    "edit, expected",
    [
        ({"duration_s": 150.0}, "holds 150.00 s, not more than the alignment interval of 180 s"),
        ({"lat_deg": 89.95}, "run.json: key start.lat_deg: 89.95 deg is outside [-89.9, 89.9] deg"),
    ],
)
def test_impossible_runs_are_refused(tmp_path, capsys, edit, expected, run_cli):
    run = independent_run(tmp_path, **edit)
    status, _, err = run_cli("navigate", run)
    assert status == 2 and expected in err
    assert not (run / "nav.csv").exists()


def rewrite(run, change):
    log = imu_log.read_log(run / "imu.txt")
    omega, f = log.omega_dps.copy(), log.f_mps2.copy()
    change(omega, f)
    imu_log.write_log(run / "imu.txt", imu_log.ImuLog(log.t_s, omega, f))


def test_moving_during_alignment_is_refused(tmp_path, capsys, run_cli):
    run = independent_run(tmp_path)

    def taxi(omega, f):
        f[6000:6500, 1] += 1.5  # brakes off for 5 s: 1.5 m/s^2 forward

    rewrite(run, taxi)
    status, _, err = run_cli("navigate", run)
    assert status == 2 and "alignment interval (first 180 s): the aircraft accelerates" in err


def test_rates_in_rad_per_s_are_recognised(tmp_path, capsys, run_cli):
    run = independent_run(tmp_path)

    def to_radps(omega, f):
        omega *= math.pi / 180.0

    rewrite(run, to_radps)
    status, _, err = run_cli("navigate", run)
    assert status == 2 and "rad/s instead of deg/s" in err


def test_bare_log_needs_the_start_point(tmp_path, capsys, run_cli):
    run = independent_run(tmp_path)
    (run / "run.json").unlink()
    status, _, err = run_cli("navigate", run / "imu.txt")
    assert status == 2 and "give the start point with --lat-deg" in err
    status, out, _ = run_cli(
        "navigate",
        run / "imu.txt",
        "--lat-deg",
        55.7,
        "--lon-deg",
        37.6,
        "--alt-m",
        150.0,
        "--align-s",
        180,
    )
    assert status == 0 and "wrote" in out
    assert (run / "nav.csv").exists()


def test_broken_run_json_is_named(tmp_path, capsys, run_cli):
    run = independent_run(tmp_path)
    (run / "run.json").write_text('{"start": {"lat_deg": "north"}}')
    status, _, err = run_cli("navigate", run)
    assert status == 2 and "run.json: key start.lat_deg should be a number" in err


def test_missing_file_and_empty_log(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        imu_log.read_log(tmp_path / "absent.txt")
    (tmp_path / "empty.txt").write_text(imu_log.HEADER + "\n")
    with pytest.raises(InputError, match="holds no samples"):
        imu_log.read_log(tmp_path / "empty.txt")


def test_navigate_writes_nav_csv_and_is_deterministic(tmp_path, capsys, run_cli):
    run = independent_run(tmp_path)
    status, out, _ = run_cli("navigate", run)
    assert status == 0
    first = (run / "nav.csv").read_bytes()
    frame = tables.read_csv(run / "nav.csv")
    assert tuple(frame.columns) == tables.NAV_COLUMNS and len(frame) == 2000
    assert frame["t_s"].iloc[0] == pytest.approx(180.0)
    assert "alignment's own latitude estimate, from the sensors alone" in out
    assert "the given one): 55.70000 deg, given 55.70000 deg" in out
    run_cli("navigate", run)
    assert (run / "nav.csv").read_bytes() == first


@pytest.mark.parametrize(
    "flags, expected",
    [
        (["--alt-m", "nan"], "--alt-m: expected a number in m, found nan"),
        (["--align-s", "inf"], "--align-s: expected a number in s, found inf"),
        (["--out", "/proc/no/such/place"], "ins_sim: /proc/no: No such file or directory"),
    ],
)
def test_impossible_flags_are_refused_in_one_line(tmp_path, capsys, flags, expected, run_cli):
    run = independent_run(tmp_path)
    status, _, err = run_cli("navigate", run, *flags)
    assert status == 2 and expected in err and err.count("\n") == 1


def test_bad_rate_in_run_json_is_named(tmp_path, capsys, run_cli):
    run = independent_run(tmp_path)
    settings = json.loads((run / "run.json").read_text())
    settings["imu"]["rate_hz"] = 0
    (run / "run.json").write_text(json.dumps(settings))
    status, _, err = run_cli("navigate", run)
    assert status == 2 and "key imu.rate_hz should be a positive rate in Hz" in err


def test_files_are_readable_as_the_umask_says(tmp_path, capsys, run_cli):
    import os
    import stat

    run = independent_run(tmp_path)
    old = os.umask(0o022)
    try:
        assert run_cli("navigate", run, "--no-report")[0] == 0
        assert run_cli("stationary", "--out", tmp_path / "still", "--duration-s", 200)[0] == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((run / "nav.csv").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "still").stat().st_mode) == 0o755


def test_a_run_never_replaces_a_folder_that_is_not_a_run(tmp_path, capsys, run_cli):
    keep = tmp_path / "thesis"
    keep.mkdir()
    (keep / "chapter1.tex").write_text("precious")
    status, _, err = run_cli("stationary", "--out", keep, "--duration-s", 200)
    assert status == 2 and "exists and is not a run directory" in err
    assert (keep / "chapter1.tex").read_text() == "precious"
    run = tmp_path / "again"
    assert run_cli("stationary", "--out", run, "--duration-s", 200)[0] == 0
    assert run_cli("stationary", "--out", run, "--duration-s", 300)[0] == 0  # a run may be replaced
    assert len(imu_log.read_log(run / "imu.txt")) == 30000


def test_study_refuses_a_run_it_does_not_use(tmp_path, capsys, run_cli):
    status, _, err = run_cli("study", "alignment", tmp_path)
    assert status == 2 and "study alignment works at rest and takes no run" in err
    run = independent_run(tmp_path)
    (run / "truth.csv").unlink(missing_ok=True)
    status, _, err = run_cli("study", "position", run, "--out", tmp_path / "out")
    assert status == 2 and "needs truth.csv" in err


@pytest.mark.slow
def test_two_processes_write_the_same_bytes(tmp_path):
    """Determinism across processes (compiled code loaded from numba's cache or compiled anew):
    the same run navigated twice gives identical files, report included."""
    import subprocess
    import sys

    run = tmp_path / "still"
    subprocess.run(
        [sys.executable, "-m", "ins_sim", "stationary", "--out", str(run), "--duration-s", "300"],
        check=True,
        capture_output=True,
    )
    outputs = []
    for _ in range(2):
        subprocess.run(
            [sys.executable, "-m", "ins_sim", "navigate", str(run), "--gravity", "jsbsim"],
            check=True,
            capture_output=True,
        )
        outputs.append({p.name: p.read_bytes() for p in sorted(run.iterdir()) if p.is_file()})
    assert set(outputs[0]) >= {"nav.csv", "errors.csv", "summary.json", "report.html", "report.png"}
    assert outputs[0] == outputs[1]
