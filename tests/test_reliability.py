"""The defects of the reliability issue, one test each: bounded reads, results that are numbers,
result sets written whole, nothing lost without asking, leftovers of killed writers, checked
flags of every command, and the smaller ones. Each asserts the exit status, the one-line
message, and the exact set of files before and after."""

import json
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ins_sim.files import imu_log, tables
from ins_sim.flight.stationary import stationary
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import radii_m
from ins_sim.nav.navigator import navigate
from ins_sim.nav.start import StartPoint

ROOT = Path(__file__).resolve().parent.parent
MEMORY_LIMIT_BYTES = 1 << 30
"""Address space a reader gets in the bounded-read tests: 1 GiB (numba and pandas need
about 600 MB of it just to load)."""


def files_of(folder):
    """Every path under ``folder``, relative, sorted (the exact set of files)."""
    folder = Path(folder)
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def one_line(err, *words):
    assert err.count("\n") == 1 and err.startswith("ins_sim: "), err
    for word in words:
        assert word in err, (word, err)


def limited(seconds, memory_bytes=MEMORY_LIMIT_BYTES):
    def apply():
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
        resource.setrlimit(resource.RLIMIT_CPU, (seconds, seconds))

    return apply


def in_subprocess(args, cwd, seconds=60, memory_bytes=MEMORY_LIMIT_BYTES):
    return subprocess.run(
        [sys.executable, "-m", "ins_sim", *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=seconds * 2,
        preexec_fn=limited(seconds, memory_bytes),
    )


@pytest.fixture()
def rest(tmp_path, capsys, run_cli):
    """A stationary run of 200 s (180 s of alignment), written by the stationary command."""
    run = tmp_path / "rest"
    assert run_cli("stationary", "--out", run, "--duration-s", "200")[0] == 0
    return run


# 1. Unbounded reads


@pytest.mark.slow
def test_a_huge_file_without_newline_is_refused_at_once(tmp_path):
    huge = tmp_path / "x.txt"
    with open(huge, "wb") as f:
        f.truncate(2 << 30)
    done = in_subprocess(
        ["navigate", huge, "--lat-deg", "55.7", "--lon-deg", "37.6", "--alt-m", "150"],
        tmp_path,
        seconds=30,
    )
    assert done.returncode == 2
    one_line(done.stderr, f"{huge}:1:")
    assert files_of(tmp_path) == ["x.txt"]


def test_a_long_line_is_refused_with_its_number(tmp_path, rest, capsys, run_cli):
    lines = (rest / "imu.txt").read_text().splitlines()
    lines[5] = lines[5] + "\t" + "1" * 600
    (rest / "imu.txt").write_text("\n".join(lines) + "\n")
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    one_line(err, "imu.txt:6: line longer than 512 bytes")
    assert files_of(rest) == before


def test_a_yaml_alias_bomb_is_refused_fast(tmp_path):
    scenario = (ROOT / "scenarios" / "takeoff.yaml").read_text()
    levels = ["a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    levels += [f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 9)}]" for k in range(1, 9)]
    bomb = "\n".join(levels) + "\n" + scenario.replace("align_s: 180", "align_s: *a8")
    path = tmp_path / "bomb.yaml"
    path.write_text(bomb)
    done = in_subprocess(["fly", path, "--out", tmp_path / "run"], tmp_path, seconds=20)
    assert done.returncode == 2
    one_line(done.stderr, "bomb.yaml:2: not readable YAML: aliases (*name) are not allowed")
    assert len(done.stderr) < 200
    assert files_of(tmp_path) == ["bomb.yaml"]


def test_a_huge_json_is_refused(rest, capsys, run_cli):
    settings = json.loads((rest / "run.json").read_text())
    settings["padding"] = "x" * (2 << 20)
    (rest / "run.json").write_text(json.dumps(settings))
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    one_line(err, "run.json: larger than 1048576 bytes")
    assert files_of(rest) == before


# 2. Results that are not numbers


def test_an_alignment_without_samples_is_refused(rest, capsys, run_cli):
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest, "--align-s", "0.004")
    assert status == 2
    one_line(err, "--align-s: 0.004 s is outside [1, 8.64e+06] s")
    assert files_of(rest) == before


def test_a_sample_beyond_any_imu_is_refused_with_its_line(rest, capsys, run_cli):
    lines = (rest / "imu.txt").read_text().splitlines()
    fields = lines[18_500].split("\t")
    fields[6] = "+1e300"
    lines[18_500] = "\t".join(fields)
    (rest / "imu.txt").write_text("\n".join(lines) + "\n")
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    one_line(
        err, "imu.txt:18501: specific force 1e+300 m/s^2 on axis z3 is beyond what an IMU reads"
    )
    assert files_of(rest) == before


@pytest.mark.parametrize("value, found", [("nan", "missing"), ("1e300", "1e+300")])
def test_a_truth_row_that_is_not_a_number_is_refused(rest, capsys, value, found, run_cli):
    lines = (rest / "truth.csv").read_text().splitlines()
    fields = lines[19_000].split(",")
    fields[3] = value
    lines[19_000] = ",".join(fields)
    (rest / "truth.csv").write_text("\n".join(lines) + "\n")
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    one_line(err, f"truth.csv:19001: column alt_m is {found}; expected a finite number")
    assert files_of(rest) == before


def test_a_baro_loop_too_fast_to_be_stable_is_refused_before_navigating(rest, capsys, run_cli):
    """A baro loop of 1 ms in 10 ms Euler steps would diverge; the flag's range
    (nav.vertical.BARO_TIME_LIMITS_S) refuses it before anything is navigated."""
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest, "--vertical", "baro3", "--baro-time-s", "0.001")
    assert status == 2
    one_line(err, "--baro-time-s: 0.001 s is outside")
    assert files_of(rest) == before


CENTRE = {"lat_deg": 55.7, "lon_deg": 37.6, "alt_m": 150.0, "align_s": 180.0, "nav_s": 170.0}
"""Start, alignment and navigation time of the log that falls through the Earth's centre."""


def log_through_the_centre():
    """(ImuLog, first non-finite sample time in s) of a log the navigator cannot survive, every
    number within what the reader takes: an ideal alignment of an aircraft at rest, level and
    heading North (flight.stationary), then a specific force F straight down, F just below the
    reader's bound of 50 g (imu_log.MAX_SPECIFIC_FORCE_MPS2), and the Earth rate.

    The navigated aircraft falls: h = -(F + g) t^2 / 2 reaches -R_N, the Earth's centre, after
    about 160 s at 49 km/s, where the transport rate V/(R + h) of eq. 3.6 is singular. F is
    tuned by bisection, to the log's 1e-9 m/s^2, until a sample lands within micrometres of the
    centre; there the explicit Euler step turns the velocity by Omega dt >> 1 rad, which
    multiplies it, the next rate is larger still, and the state overflows to inf and NaN."""
    position = (CENTRE["lat_deg"], CENTRE["lon_deg"], CENTRE["alt_m"])
    start = StartPoint(*position)
    at_rest, _ = stationary(*position, 0.0, 0.0, 0.0, CENTRE["align_s"] + CENTRE["nav_s"])
    base = imu_log.as_written(at_rest)
    n0 = round(CENTRE["align_s"] * 100.0)

    def log_of(force_mps2):
        f = base.f_mps2.copy()
        f[n0:] = (0.0, 0.0, -force_mps2)
        return imu_log.ImuLog(base.t_s, base.omega_dps, f)

    def radius_m(force_mps2):
        """R_N + h at each navigation sample, the distance to the centre along the normal."""
        nav = navigate(log_of(force_mps2), start, NavigatorConfig(align_s=CENTRE["align_s"])).frame
        return radii_m(np.radians(nav["lat_deg"].to_numpy()))[1] + nav["alt_m"].to_numpy(), nav

    def decimals(x):
        return float(f"{x:.9f}")  # what the log's 9 decimals read back as

    low = decimals(imu_log.MAX_SPECIFIC_FORCE_MPS2 - 0.33)
    r, _ = radius_m(low)
    k = int(np.flatnonzero(r < 0.0)[0]) - 1  # the last sample before the centre at F = low
    high = low
    while radius_m(high)[0][k] > 0.0:  # a stronger push reaches the centre by sample k
        high = decimals(high + 0.01)
        assert high <= imu_log.MAX_SPECIFIC_FORCE_MPS2, "no force within 50 g lands on it"
    while True:
        middle = decimals(0.5 * (low + high))
        if middle in (low, high):
            break
        if radius_m(middle)[0][k] > 0.0:
            low = middle
        else:
            high = middle
    for force in (low, high):
        _, nav = radius_m(force)
        bad = ~np.isfinite(nav.to_numpy()).all(axis=1)
        if bad.any():
            return log_of(force), float(nav["t_s"].iloc[int(np.flatnonzero(bad)[0])])
    raise AssertionError(f"a sample {radius_m(low)[0][k]:.3g} m from the centre did not diverge")


def test_a_diverging_navigation_writes_nothing(tmp_path, capsys, run_cli):
    """A log within every bound of the reader whose navigation diverges to non-finite numbers
    (log_through_the_centre): navigate refuses to write it (app/navigate.py's check of
    the result), naming the log and the time, and the folder keeps only the log."""
    log, diverged_s = log_through_the_centre()
    assert np.abs(log.f_mps2).max() <= imu_log.MAX_SPECIFIC_FORCE_MPS2
    assert np.abs(log.omega_dps).max() <= imu_log.MAX_RATE_DPS
    folder = tmp_path / "centre"
    folder.mkdir()
    imu_log.write_log(folder / "imu.txt", log)
    before = files_of(folder)
    flags = [f"--{key.replace('_', '-')}={CENTRE[key]}" for key in list(CENTRE)[:4]]
    status, out, err = run_cli("navigate", folder / "imu.txt", *flags)
    assert status == 2 and out == ""
    assert err == (
        f"ins_sim: {folder / 'imu.txt'}: the navigation diverged to non-finite values at "
        f"t = {diverged_s:.2f} s; nothing written\n"
    )
    assert files_of(folder) == before


def test_compare_refuses_a_truncated_nav_csv(rest, capsys, run_cli):
    assert run_cli("navigate", rest)[0] == 0
    assert run_cli("navigate", rest, "--gravity", "somigliana", "--name", "somi")[0] == 0
    nav = rest / "nav-somi.csv"
    nav.write_bytes(nav.read_bytes()[:-30])
    status, _, err = run_cli("compare", rest, nav)
    assert status == 2
    one_line(err, "nav-somi.csv", "does not match its manifest")
    assert not (rest / "compare").exists()


# 3. A result set is one unit


def test_a_result_name_too_long_writes_nothing(rest, capsys, run_cli):
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest, "--name", "n" * 236)
    assert status == 2
    one_line(err, "--name: result name", "at most 64 characters")
    assert files_of(rest) == before


def test_a_set_replaced_halfway_is_not_taken_for_a_result(rest, capsys, tmp_path, run_cli):
    """What a SIGKILL between two renames would leave: one run's nav.csv beside another's
    errors.csv and summary.json. The manifest, written last, tells them apart."""
    assert run_cli("navigate", rest)[0] == 0
    other = tmp_path / "other"
    assert run_cli("stationary", "--out", other, "--duration-s", "200", "--alt-m", "300")[0] == 0
    assert run_cli("navigate", other)[0] == 0
    shutil.copy(other / "nav.csv", rest / "nav.csv")
    assert run_cli("navigate", rest, "--name", "b")[0] == 0
    status, _, err = run_cli("compare", rest, rest / "nav-b.csv")
    assert status == 2
    one_line(err, f"{rest / 'nav.csv'}", "does not match its manifest")


# 4. Nothing lost without asking


@pytest.fixture()
def flown_run(tmp_path, capsys, run_cli):
    """A 20 s take-off with a second, named result and a comparison beside its first result."""
    run = tmp_path / "takeoff"
    assert run_cli("fly", "takeoff", "--duration-s", "20", "--out", run)[0] == 0
    assert run_cli("navigate", run, "--gravity", "jsbsim")[0] == 0
    assert run_cli("navigate", run, "--imu", "imu-tactical.txt", "--name", "tactical")[0] == 0
    assert run_cli("compare", run, run / "nav-tactical.csv")[0] == 0
    return run


@pytest.mark.xdist_group("takeoff")
def test_flying_the_same_flight_again_keeps_its_results(flown_run, capsys, run_cli):
    before = {
        p: (flown_run / p).read_bytes() for p in files_of(flown_run) if (flown_run / p).is_file()
    }
    status, out, _ = run_cli("fly", "takeoff", "--duration-s", "20", "--out", flown_run)
    assert status == 0 and "kept" in out
    assert {
        p: (flown_run / p).read_bytes() for p in files_of(flown_run) if (flown_run / p).is_file()
    } == before


@pytest.mark.xdist_group("takeoff")
def test_flying_the_same_flight_again_keeps_what_later_commands_added(flown_run, capsys, run_cli):
    """corrupt and gnss add a log, fixes and their run.json entries to the run (make studies
    corrupts cruise-1h): the same flight again keeps them all; another flight still asks."""
    assert run_cli("corrupt", flown_run, "--preset", "consumer", "--name", "cheap")[0] == 0
    assert run_cli("gnss", flown_run, "--name", "rx")[0] == 0
    before = {
        p: (flown_run / p).read_bytes() for p in files_of(flown_run) if (flown_run / p).is_file()
    }
    assert {"imu-cheap.txt", "gnss-rx.csv"} <= set(before)
    status, out, _ = run_cli("fly", "takeoff", "--duration-s", "20", "--out", flown_run)
    assert status == 0 and "kept" in out
    assert {
        p: (flown_run / p).read_bytes() for p in files_of(flown_run) if (flown_run / p).is_file()
    } == before
    status, _, err = run_cli("fly", "takeoff", "--duration-s", "21", "--out", flown_run)
    assert status == 2
    one_line(err, "holds results made from its flight", "--force")


@pytest.mark.xdist_group("takeoff")
def test_flying_another_flight_over_results_asks_for_force(flown_run, capsys, run_cli):
    before = files_of(flown_run)
    status, _, err = run_cli("fly", "takeoff", "--duration-s", "21", "--out", flown_run)
    assert status == 2
    one_line(err, "holds results made from its flight", "nav-tactical.csv", "--force")
    assert files_of(flown_run) == before
    status, _, _ = run_cli("fly", "takeoff", "--duration-s", "21", "--out", flown_run, "--force")
    assert status == 0
    assert files_of(flown_run) == ["imu-tactical.txt", "imu.txt", "run.json", "truth.csv"]


def test_navigate_out_into_another_flights_run_is_refused(rest, tmp_path, capsys, run_cli):
    other = tmp_path / "other"
    assert run_cli("stationary", "--out", other, "--duration-s", "200", "--alt-m", "300")[0] == 0
    assert run_cli("navigate", other)[0] == 0
    before = {p: (other / p).read_bytes() for p in files_of(other)}
    status, _, err = run_cli("navigate", rest, "--out", other)
    assert status == 2
    one_line(err, f"{other}", "belongs to another flight")
    assert {p: (other / p).read_bytes() for p in files_of(other)} == before


def test_a_log_of_another_flight_is_refused(rest, tmp_path, capsys, run_cli):
    other = tmp_path / "other"
    assert run_cli("stationary", "--out", other, "--duration-s", "200", "--alt-m", "300")[0] == 0
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest, "--imu", other / "imu.txt")
    assert status == 2
    one_line(err, "imu.txt", "is not a log of this run's flight")
    assert files_of(rest) == before


def test_truth_of_another_start_is_refused(rest, capsys, run_cli):
    settings = json.loads((rest / "run.json").read_text())
    settings["start"]["lat_deg"] = 55.8
    (rest / "run.json").write_text(json.dumps(settings))
    before = files_of(rest)
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    one_line(err, "truth.csv", "starts at lat 55.7", "run.json")
    assert files_of(rest) == before


@pytest.mark.xdist_group("takeoff")
def test_truth_shifted_by_a_whole_sample_is_noticed(tmp_path, capsys, run_cli):
    run = tmp_path / "takeoff"
    assert run_cli("fly", "takeoff", "--duration-s", "20", "--out", run)[0] == 0
    truth = tables.read_csv(run / "truth.csv")
    columns = [c for c in truth.columns if c != "t_s"]
    truth.loc[1:, columns] = truth[columns].iloc[:-1].to_numpy()
    tables.write_csv(run / "truth.csv", truth)
    before = files_of(run)
    status, _, err = run_cli("navigate", run)
    assert status == 2
    one_line(err, "truth.csv", "1 sample", "against the log")
    assert files_of(run) == before


# 5. Leftovers of killed writers


def test_the_newest_run_is_never_a_killed_writers_leftover(tmp_path, capsys, monkeypatch, run_cli):
    monkeypatch.chdir(tmp_path)
    assert run_cli("stationary", "--out", "runs/rest", "--duration-s", "200")[0] == 0
    dead = tmp_path / "runs" / ".rest.999999999.abcd.ins_sim-tmp"
    dead.mkdir()
    shutil.copy(tmp_path / "runs" / "rest" / "imu.txt", dead / "imu.txt")
    status, out, _ = run_cli("navigate")
    assert status == 0 and "runs/rest/imu.txt" in out
    assert not dead.exists()


# 6. Every command checks its flags


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--duration-s", "-10"], "--duration-s: -10 s is outside"),
        (["--duration-s", "nan"], "--duration-s: expected a number in s, found nan"),
        (["--duration-s", "0"], "--duration-s: 0 s is outside"),
        (["--lat-deg", "95"], "--lat-deg: 95 deg is outside [-89.9, 89.9] deg"),
        (["--duration-s", "100"], "--duration-s: 100 s is not longer than the alignment of 180 s"),
        (["--theta-deg", "91"], "--theta-deg: 91 deg is outside [-90, 90] deg"),
    ],
)
def test_stationary_checks_its_flags(tmp_path, capsys, flags, words, run_cli):
    status, _, err = run_cli("stationary", "--out", tmp_path / "run", *flags)
    assert status == 2
    one_line(err, words)
    assert files_of(tmp_path) == []


def test_a_range_error_of_run_json_names_run_json(rest, capsys, run_cli):
    settings = json.loads((rest / "run.json").read_text())
    settings["start"]["lat_deg"] = 95.0
    (rest / "run.json").write_text(json.dumps(settings))
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    one_line(err, "run.json: key start.lat_deg: 95 deg is outside [-89.9, 89.9] deg")


# 7. The smaller ones


def test_a_bom_without_a_header_keeps_the_first_sample(tmp_path, rest):
    lines = (rest / "imu.txt").read_text().splitlines()[1:]
    (rest / "imu.txt").write_bytes(b"\xef\xbb\xbf" + ("\n".join(lines) + "\n").encode())
    assert len(imu_log.read_log(rest / "imu.txt")) == len(lines)


@pytest.mark.parametrize(
    "field, shown",
    [("1_0", "'1_0'"), ("\u0661\u0662", "'١٢'"), ("+1.0\u00a0+2.0", "'+1.0\\xa0+2.0'")],
)
def test_odd_numbers_are_named_with_their_line(rest, capsys, field, shown, run_cli):
    lines = (rest / "imu.txt").read_text().splitlines()
    fields = lines[100].split("\t")
    fields[2] = field
    lines[100] = "\t".join(fields)
    (rest / "imu.txt").write_text("\n".join(lines) + "\n")
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    assert "imu.txt:101:" in err and err.count("\n") == 1


def test_a_duplicated_yaml_key_is_refused(tmp_path, capsys, run_cli):
    text = (
        (ROOT / "scenarios" / "takeoff.yaml")
        .read_text()
        .replace("settle_s: 30\n", "settle_s: 30\nsettle_s: 40\n")
    )
    path = tmp_path / "twice.yaml"
    path.write_text(text)
    status, _, err = run_cli("fly", path, "--out", tmp_path / "run")
    assert status == 2
    one_line(err, "twice.yaml:", "key 'settle_s' is given twice")
    assert files_of(tmp_path) == ["twice.yaml"]


def test_an_empty_sensor_error_name_is_refused(rest, capsys, run_cli):
    before = files_of(rest)
    status, _, err = run_cli("corrupt", rest, "--preset", "tactical", "--name", "")
    assert status == 2
    one_line(err, "--name: sensor-error name '' may hold only letters")
    assert files_of(rest) == before


@pytest.mark.parametrize("value", ["1_0,0,0", "\u0661,0,0"])
def test_a_flags_numbers_are_ascii_decimals_as_in_a_log(rest, capsys, value, run_cli):
    """float() reads "1_0" as 10 and Arabic-Indic digits as numbers; a log's reader refuses
    both (bounded.NUMBER), and so do the flags."""
    before = files_of(rest)
    status, _, err = run_cli("corrupt", rest, "--gyro-bias-dph", value, "--name", "b")
    assert status == 2
    one_line(err, "--gyro-bias-dph: expected numbers separated by commas")
    assert files_of(rest) == before


def test_a_folder_of_someone_elses_files_keeps_them(rest, capsys, tmp_path, run_cli):
    """allan into a folder of someone else's files: they are kept and named (files.outputs;
    it used to print "ins_sim: : ... exists", then refused the folder whole)."""
    assert run_cli("corrupt", rest, "--preset", "tactical", "--name", "t")[0] == 0
    occupied = tmp_path / "occupied"
    occupied.mkdir()
    (occupied / "notes.txt").write_text("mine\n")
    status, out, _ = run_cli("allan", rest, "--imu", "t", "--out", occupied)
    assert status == 0 and f"kept what {occupied} holds besides: notes.txt" in out
    assert (occupied / "notes.txt").read_text() == "mine\n"
    assert "allan.json" in files_of(occupied)


def test_montecarlo_checks_the_altimeter_flags_as_navigate_does(rest, capsys, run_cli):
    before = files_of(rest)
    status, _, err = run_cli(
        "montecarlo", rest, "--runs", "2", "--vertical", "baro3", "--baro-bias-m", "1e9"
    )
    assert status == 2
    one_line(err, "--baro-bias-m: 1e+09 m is outside [-10000, 10000] m")
    assert files_of(rest) == before


@pytest.mark.slow
def test_ctrl_c_prints_one_line_and_writes_nothing(tmp_path):
    # Python's own SIGINT handler, as under a terminal: a suite started as a shell's
    # background job inherits SIGINT ignored, and the flight would then run to its end
    script = (
        "import signal, threading, os, sys\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "from ins_sim import cli\n"
        "threading.Timer(6.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        f"sys.exit(cli.main(['fly', 'cruise-1h', '--out', {str(tmp_path / 'run')!r}]))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 130, done.stderr[-3000:]
    assert done.stderr == "ins_sim: interrupted; nothing written\n"
    assert files_of(tmp_path) == []


def test_library_warnings_never_reach_the_user(rest, capsys, run_cli):
    """An alignment on a log that reads no rate at all makes numpy warn inside the package;
    the user sees the one-line refusal only."""
    log = imu_log.read_log(rest / "imu.txt")
    zero = imu_log.ImuLog(log.t_s, np.zeros_like(log.omega_dps), log.f_mps2)
    imu_log.write_log(rest / "imu.txt", zero)
    status, _, err = run_cli("navigate", rest)
    assert status == 2
    one_line(err, "far below Earth rate")


def test_an_os_error_names_its_file(rest, capsys, tmp_path, run_cli):
    locked = tmp_path / "locked"
    locked.mkdir()
    os.chmod(locked, 0o500)
    try:
        if os.access(locked, os.W_OK):
            pytest.skip("running as a user who writes into read-only folders (root)")
        status, _, err = run_cli("navigate", rest, "--out", locked)
        assert status == 2
        one_line(err, f"{locked}", "Permission denied")
    finally:
        os.chmod(locked, 0o700)
