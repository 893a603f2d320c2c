"""Grading a student's trajectory of the take-off (scenarios/takeoff.yaml, flown once per test
process): trajectories written by the tests' own navigator (tests/student.py, which shares no
code with the package) pass when right, with the manual's gravity or WGS-84 normal gravity,
and fail with the heading counted the wrong way, without the Coriolis term, with the log's
deg/s taken for rad/s, or for half the flight. The grader's numbers are checked against an
independent distance (ECEF), and the project's own navigate output passes through the
command line, as the README tells a teacher to check the grader."""

import base64
import functools
import json
import re

import numpy as np
import pytest
import student
from flights import flown

from ins_sim import api, cli
from ins_sim.files import runs, tables
from ins_sim.files.outputs import MANIFEST
from ins_sim.practicum import grade, grade_page, handout
from ins_sim.practicum.criteria import CRITERIA, load_criteria
from ins_sim.practicum.trajectory import read_trajectory
from ins_sim.report import page as report_page

pytestmark = pytest.mark.xdist_group("takeoff")
WGS84_A, WGS84_E2 = 6378137.0, 6.69437999014e-3  # NIMA TR8350.2 table 3.1, written again


@functools.cache
def takeoff():
    """(run directory, Key, the log's columns as lists, run.json) of the take-off."""
    _, run_dir = flown("takeoff")
    settings = json.loads((run_dir / "run.json").read_text())
    return run_dir, grade.load_key(run_dir), student.read_log(run_dir / "imu.txt"), settings


@functools.cache
def rows_of(log=None, **fault):
    """The tests' own navigator on the take-off's log (or the run's log named ``log``), with
    a fault or none."""
    run_dir, _, (t, omega, f), settings = takeoff()
    if log is not None:
        t, omega, f = student.read_log(run_dir / log)
    start = settings["start"]
    return student.navigate(
        t,
        omega,
        f,
        start["lat_deg"],
        start["lon_deg"],
        start["alt_m"],
        settings["align_s"],
        **fault,
    )


def write(path, rows, columns=10, sep=" ", header="t широта долгота высота", newline="\n"):
    """A student's file: a header, then rows of ``columns`` numbers with 10 decimals."""
    body = [sep.join(f"{x:.10f}" for x in row[:columns]) for row in rows]
    path.write_bytes(newline.join([header, *body, ""]).encode("utf-8"))
    return path


def graded(path):
    _, key, _, _ = takeoff()
    return grade.grade(key, read_trajectory(path), load_criteria())


def ecef(lat_deg, lon_deg, h_m):
    """Geodetic to Earth-centred coordinates (Groves 2nd ed. eq. 2.112), written again."""
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * np.sin(lat) ** 2)
    return np.array(
        [
            (n + h_m) * np.cos(lat) * np.cos(lon),
            (n + h_m) * np.cos(lat) * np.sin(lon),
            (n * (1.0 - WGS84_E2) + h_m) * np.sin(lat),
        ]
    )


def horizontal_m(true_row, row):
    """The ECEF difference projected on the true position's horizontal plane, m."""
    lat, lon = np.radians(true_row["lat_deg"]), np.radians(true_row["lon_deg"])
    up = np.array([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)])
    d = ecef(row["lat_deg"], row["lon_deg"], row["alt_m"]) - ecef(
        true_row["lat_deg"], true_row["lon_deg"], true_row["alt_m"]
    )
    return float(np.linalg.norm(d - np.dot(d, up) * up))


def test_a_correct_student_passes_and_the_numbers_are_right(tmp_path):
    rows = rows_of()
    result = graded(write(tmp_path / "good.txt", rows, header="t, φ, λ, h, VE, VN, VU, ψ, θ, γ"))
    assert result.passed, grade.grade_lines(result)
    assert [e["name"] for e in result.criteria] == list(CRITERIA)
    found = {e["name"]: e for e in result.criteria}
    run_dir, _, _, _ = takeoff()
    truth = tables.read_csv(run_dir / "truth.csv")
    true_end = truth[np.isclose(truth["t_s"], rows[-1][0])].iloc[0]
    last = dict(zip(("t_s", "lat_deg", "lon_deg", "alt_m"), rows[-1]))
    # the same formula of two sides: 10 decimals of a degree are 11 micrometres (ten places)
    assert found["horizontal_end"]["value"] == pytest.approx(horizontal_m(true_end, last), abs=1e-3)
    assert found["vertical_end"]["value"] == pytest.approx(
        abs(last["alt_m"] - true_end["alt_m"]), abs=1e-3
    )
    # the package navigates the same method: the two agree to the file's rounding and the
    # order of floating-point sums, far below the metre
    assert found["horizontal_from_reference"]["value"] < 0.01
    assert found["vertical_from_reference"]["value"] < 0.01
    assert found["coverage"]["value"] == pytest.approx(0.01, abs=1e-6), "every sample, 100 Hz"


def test_normal_gravity_in_four_columns_with_commas_and_crlf_passes(tmp_path):
    rows = rows_of(gravity="normal")
    path = write(tmp_path / "normal.csv", rows, 4, ",", "время,широта,долгота,высота", "\r\n")
    result = graded(path)
    assert result.passed, grade.grade_lines(result)
    names = {e["name"] for e in result.criteria}
    assert "velocity_from_reference" not in names, "4 columns: no velocity criterion"


@pytest.mark.parametrize(
    "fault",
    [{"heading_sign": -1}, {"coriolis": False}, {"degrees_as_radians": True}],
    ids=["heading-counted-east", "no-coriolis", "degrees-as-radians"],
)
def test_a_student_with_a_fault_fails(tmp_path, fault):
    result = graded(write(tmp_path / "wrong.txt", rows_of(**fault)))
    failed = {e["name"] for e in result.criteria if not e["pass"]}
    assert not result.passed
    assert {"horizontal_end", "horizontal_from_reference", "vertical_from_reference"} <= failed


def test_a_trajectory_of_another_log_of_the_run_is_recognised(tmp_path, run_cli):
    """Navigated from imu-tactical.txt (the tests' own navigator), graded with --imu tactical:
    PASS into tactical-grade/. Graded again without --imu, the grade fails against imu.txt and
    says which log it fits, and refuses to replace the earlier PASS; with --force it does and
    says so."""
    run_dir, _, _, _ = takeoff()
    path = write(tmp_path / "tactical.txt", rows_of("imu-tactical.txt"))
    folder = tmp_path / "tactical-grade"
    status, out, _ = run_cli("grade", run_dir, path, "--imu", "tactical")
    assert status == 0 and "PASS: all 7 criteria met" in out and "hint:" not in out
    passed = (folder / "grade.json").read_bytes()
    status, out, err = run_cli("grade", run_dir, path)
    assert status == 2 and out == ""
    assert err.strip().split(": ", 1)[1] == (
        f"{folder}: holds an earlier grade (PASS of {path} against log "
        "imu-tactical.txt); write this grade elsewhere with --out, or replace it with --force"
    )
    assert (folder / "grade.json").read_bytes() == passed
    status, out, _ = run_cli("grade", run_dir, path, "--force")
    assert status == 0 and "FAIL:" in out
    assert (
        "hint: looks like imu-tactical.txt (7 of 7 criteria met against it): grade with "
        "--imu tactical" in out
    )
    assert f"replaced the grade {folder} held before: an earlier grade (PASS of {path}" in out
    document = json.loads((folder / "grade.json").read_text())
    assert document["pass"] is False
    assert document["other_logs"]["imu-tactical.txt"] == 7 > document["other_logs"]["imu.txt"]
    page = (folder / "grade.html").read_text()
    assert "hint: looks like imu-tactical.txt (7 of 7 criteria met against it)" in page
    assert page.index("hint: looks like") < page.index("<table")


def truth_rows(**negated):
    """The take-off's truth from the end of the alignment, each angle of ``negated`` (psi,
    theta, gamma: True) written with the opposite sign."""
    run_dir, key, _, _ = takeoff()
    truth = tables.read_csv(run_dir / "truth.csv")
    rows = truth[truth["t_s"] >= key.nav_start_s - 1e-6][list(tables.NAV_COLUMNS)].copy()
    for angle in negated:
        rows[f"{angle}_deg"] = -rows[f"{angle}_deg"]
    return rows.to_numpy().tolist()


@pytest.mark.parametrize(
    "negated,said",
    [
        ({"psi": True}, ["psi looks counted toward East"]),
        ({"theta": True}, ["theta looks of the wrong sign"]),
        ({"psi": True, "gamma": True}, ["psi looks counted toward East", "gamma looks of"]),
    ],
    ids=["psi-east", "theta", "psi-and-gamma"],
)
def test_a_sign_slip_in_the_angles_is_diagnosed(tmp_path, negated, said):
    """The flight's own attitude with psi counted toward East (or theta, gamma negated) fails
    on attitude alone and the grade says which angle; the attitude as flown passes."""
    right = graded(write(tmp_path / "truth.txt", truth_rows()))
    assert right.passed and right.document["diagnosis"] == [], grade.grade_lines(right)
    result = graded(write(tmp_path / "slip.txt", truth_rows(**negated)))
    failed = [e["name"] for e in result.criteria if not e["pass"]]
    assert failed == ["attitude_from_reference"]
    assert len(result.document["diagnosis"]) == len(said)
    for line, start in zip(result.document["diagnosis"], said):
        assert line.startswith(start), line
    assert grade.grade_lines(result)[-1].startswith("hint: ")


def test_half_the_flight_fails_on_coverage(tmp_path):
    rows = rows_of()
    result = graded(write(tmp_path / "half.txt", rows[: len(rows) // 2]))
    failed = {e["name"]: e for e in result.criteria if not e["pass"]}
    assert list(failed) == ["coverage"]
    half_s = rows[-1][0] - rows[len(rows) // 2 - 1][0]
    assert failed["coverage"]["value"] == pytest.approx(half_s, abs=1e-6)


def test_every_tenth_row_passes_and_a_stricter_teacher_fails_it(tmp_path):
    path = write(tmp_path / "tenth.txt", rows_of()[::10], 4)
    assert graded(path).passed
    strict = tmp_path / "strict.yaml"
    strict.write_text("horizontal_end:\n  factor: 0\n  margin_m: 1.0\n")
    _, key, _, _ = takeoff()
    result = grade.grade(key, read_trajectory(path), load_criteria(strict))
    assert [(e["name"], e["pass"], e["bound"]) for e in result.criteria] == [
        ("horizontal_end", False, 1.0)
    ]


def test_the_projects_own_navigator_passes_through_the_command_line(tmp_path, capsys):
    """The README's check of the grader: navigate writes nav.csv, grade accepts it."""
    run_dir, _, _, _ = takeoff()
    navigated = api.navigate(run_dir, gravity="somigliana", out=tmp_path, write=True, report=False)
    nav = navigated.written[0]
    assert nav.name == runs.RESULT_FILES["nav"]
    assert cli.main(["grade", str(run_dir), str(nav), "--out", str(tmp_path / "g")]) == 0
    out = capsys.readouterr().out
    assert "PASS: all 7 criteria met" in out
    document = json.loads((tmp_path / "g" / "grade.json").read_text())
    assert document["pass"] is True and document["trajectory"]["columns"] == 10
    page = (tmp_path / "g" / "grade.html").read_text()
    assert page.count("data:image/png;base64,") == 5 and "http" not in page
    # each plot at its PNG's own size, with a caption; the track in km as report.png's
    images = re.findall(r'base64,([^"]+)" width="(\d+)" height="(\d+)"', page)
    assert len(images) == 5
    for data, width, height in images:
        assert report_page.png_size(base64.b64decode(data)) == (int(width), int(height))
    assert page.count("<figcaption>") == 5 and "Ground track, km East and North" in page
    _, key, _, _ = takeoff()
    result = grade.grade(key, read_trajectory(nav), load_criteria())
    ax = grade_page.track_figure(key, result).axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("East of start, km", "North of start, km")
    assert max(abs(v) for v in ax.get_xlim()) < 200.0  # km: the take-off spans some 30


def test_a_handout_holds_the_log_and_nothing_of_the_flight(tmp_path):
    run_dir, _, _, _ = takeoff()
    out = tmp_path / "handout"
    assert cli.main(["handout", str(run_dir), "--out", str(out), "--imu", "tactical"]) == 0
    shown = sorted(p.name for p in out.iterdir() if p.name != MANIFEST)
    assert shown == sorted(handout.HANDOUT_FILES)
    assert sorted(json.loads((out / MANIFEST).read_text())["files"]) == shown
    assert (out / "imu.txt").read_bytes() == (run_dir / "imu-tactical.txt").read_bytes()
    truth = tables.read_csv(run_dir / "truth.csv")
    end = truth.iloc[-1]
    last_line = (run_dir / "truth.csv").read_bytes().splitlines()[-1]
    for name in ("start.txt", "README.txt"):
        data = (out / name).read_bytes()
        assert b"truth" not in data.lower()
        assert last_line not in data
        for digits in (3, 4, 6, 10):
            for value in (end["lat_deg"], end["lon_deg"]):
                assert f"{value:.{digits}f}".encode() not in data, (name, digits)
    start = dict(
        line.split(" = ")
        for line in (out / "start.txt").read_text().splitlines()
        if not line.startswith("#")
    )
    first = truth.iloc[0]
    assert float(start["lat_deg"]) == pytest.approx(first["lat_deg"], abs=1e-10)
    assert float(start["alt_m"]) == pytest.approx(first["alt_m"], abs=1e-4)
    assert float(start["nav_start_s"]) == first["t_s"] + float(start["align_s"])
