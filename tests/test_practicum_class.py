"""A class of three from a stationary run made from the formulas (fast, no JSBSim): three
different logs each reproducible from the roster's seed and run.json alone, hand-outs without
the truth, and a folder of three submissions (a right one named by the student's Cyrillic
name, a wrong one, an unreadable one) graded into the right table with exit status 0; a
variant's trajectory handed in for another variant is recognised."""

import csv
import json

import pytest
import student

from ins_sim import cli
from ins_sim.files import imu_log, tables
from ins_sim.files.outputs import MANIFEST
from ins_sim.flight.stationary import write_stationary_run
from ins_sim.practicum import classroom
from ins_sim.practicum.handout import HANDOUT_FILES
from ins_sim.sensors.error_model import corrupt_log, errors_from_mapping

ROSTER = ["Иванов Иван", "Петрова, Анна", "O'Brien Seán"]
SEED = 4


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """The folder of a class of three at rest: 180 s of alignment and 240 s of navigation, in
    which the tactical preset's variants part by more than the grading margins."""
    base = tmp_path_factory.mktemp("class")
    run = base / "rest"
    write_stationary_run(run, 55.97, 37.41, 191.0, -30.0, 0.45, 0.0, 420.0, 180.0)
    roster = base / "roster.txt"
    roster.write_text("\n".join(ROSTER) + "\n\n", encoding="utf-8")
    out = base / "class"
    args = ["class", str(run), "--roster", str(roster), "--seed", str(SEED), "--out", str(out)]
    assert cli.main(args) == 0
    return out


def roster_rows(folder):
    with open(folder / "key" / "roster.csv", encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def test_three_students_get_three_logs_and_a_roster(made):
    rows = roster_rows(made)
    assert [r["student"] for r in rows] == ROSTER
    assert [r["variant"] for r in rows] == ["v01", "v02", "v03"]
    logs = [(made / r["handout"] / "imu.txt").read_bytes() for r in rows]
    assert len(set(logs)) == 3, "three different logs"
    run = made / "key" / rows[0]["run"]
    settings = json.loads((run / "run.json").read_text())
    ideal = imu_log.read_log(run / "imu.txt")
    for k, (row, log) in enumerate(zip(rows, logs), start=1):
        assert sorted(p.name for p in (made / row["handout"]).iterdir()) == sorted(HANDOUT_FILES)
        assert log == (run / row["imu"]).read_bytes()
        entry = settings["sensor_errors"][row["variant"]]
        assert int(row["seed"]) == entry["seed"] == classroom.variant_seed(SEED, k)
        # the roster's seed and run.json's entry alone make the log again
        errors = errors_from_mapping(entry["errors"], "run.json")
        assert imu_log.format_log(corrupt_log(ideal, errors, entry["seed"])) == log
        assert b"truth" not in (made / row["handout"] / "README.txt").read_bytes().lower()
        assert b"truth" not in (made / row["handout"] / "start.txt").read_bytes().lower()
    assert entry["preset"] == classroom.DEFAULT_PRESET


def submission(made, variant, path, **fault):
    """The tests' own navigator on the hand-out of ``variant``, written to ``path``."""
    folder = made / "handouts" / variant
    start = {}
    for line in (folder / "start.txt").read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            key, value = line.split(" = ")
            start[key] = float(value)
    t, omega, f = student.read_log(folder / "imu.txt")
    rows = student.navigate(
        t, omega, f, start["lat_deg"], start["lon_deg"], start["alt_m"], start["align_s"], **fault
    )
    path.write_text(
        "t lat lon h\n" + "".join(" ".join(f"{x:.10f}" for x in r[:4]) + "\n" for r in rows)
    )
    return path


def test_a_folder_of_three_submissions_grades_into_the_right_table(made, tmp_path, capsys):
    subs = tmp_path / "subs"
    subs.mkdir()
    submission(made, "v01", subs / f"{ROSTER[0]}.txt")
    submission(made, "v02", subs / "V02.csv", degrees_as_radians=True)
    bad = submission(made, "v03", subs / "v03.txt")
    lines = bad.read_text().splitlines()
    lines[7] = lines[7].replace(".", ",", 2)
    bad.write_text("\n".join(lines) + "\n")
    (subs / "someone-else.txt").write_text("1 2 3 4\n")
    assert cli.main(["grade", str(made), str(subs)]) == 0
    out = capsys.readouterr().out
    with open(made / "grades" / "class-grades.csv", encoding="utf-8", newline="") as f:
        table = list(csv.DictReader(f))
    assert [(r["student"], r["variant"], r["result"]) for r in table] == [
        (ROSTER[0], "v01", "pass"),
        (ROSTER[1], "v02", "fail"),
        (ROSTER[2], "v03", "not graded"),
    ]
    assert table[2]["note"].startswith(f"{bad}:8: ")
    # each criterion's column named with its unit, its numbers at errors.csv's decimals
    assert {"horizontal_end_m", "velocity_from_reference_mps", "coverage_s"} <= set(table[0])
    cell = table[0]["horizontal_end_m"]
    assert len(cell.partition(".")[2]) == 4 and float(cell) > 0.0
    page_text = (made / "grades" / "class-grades.html").read_text()
    assert "<th>horizontal_<wbr>end, m</th>" in page_text and 'class="wrap"' in page_text
    assert "horizontal_from_reference" in table[1]["failed"].split()
    printed = next(line for line in out.splitlines() if line.startswith(ROSTER[1]))
    assert "FAIL" in printed and "horizontal_from_reference" in printed.split()
    assert f"{ROSTER[2]} (v03): {bad}:8: " in out and "not on the roster: someone-else.txt" in out
    assert sorted(p.name for p in (made / "grades").iterdir() if p.name != MANIFEST) == [
        "class-grades.csv",
        "class-grades.html",
        "v01",
        "v02",
    ]
    assert (made / "grades" / "v01" / "grade.json").is_file()


def test_the_trajectory_of_another_variant_is_recognised(made, tmp_path, capsys):
    subs = tmp_path / "subs"
    subs.mkdir()
    submission(made, "v01", subs / "v02.txt")
    assert cli.main(["grade", str(made), str(subs), "--out", str(tmp_path / "g")]) == 0
    with open(tmp_path / "g" / "class-grades.csv", encoding="utf-8", newline="") as f:
        table = {r["variant"]: r for r in csv.DictReader(f)}
    assert table["v02"]["result"] == "fail"
    assert table["v02"]["note"] == f"looks like the flight of variant v01 ({ROSTER[0]})"
    assert [table[v]["result"] for v in ("v01", "v03")] == ["missing", "missing"]


def test_a_truncated_copy_of_a_classmates_file_is_flagged(made, tmp_path):
    """v02 hands in the first 150 s of v01's file written again with six decimals: noted as a
    truncated copy of it; v01's own file and v03's honest one (another log) are not flagged."""
    subs = tmp_path / "subs"
    subs.mkdir()
    original = submission(made, "v01", subs / "v01.txt")
    submission(made, "v03", subs / "v03.txt")
    rows = [line.split() for line in original.read_text().splitlines()[1:]]
    t0 = float(rows[0][0])
    kept = [r for r in rows if float(r[0]) <= t0 + 150.0]
    (subs / "v02.txt").write_text(
        "".join(" ".join(f"{float(x):.6f}" for x in r) + "\n" for r in kept)
    )
    assert cli.main(["grade", str(made), str(subs), "--out", str(tmp_path / "g")]) == 0
    with open(tmp_path / "g" / "class-grades.csv", encoding="utf-8", newline="") as f:
        table = {r["variant"]: r for r in csv.DictReader(f)}
    assert table["v02"]["note"].startswith(
        f"a truncated copy of {ROSTER[0]}'s file v01.txt (v01): its {len(kept)} rows to "
        f"t = {float(kept[-1][0]):.2f} s are that file's, which holds {len(rows)}"
    ), table["v02"]["note"]
    assert table["v01"]["note"] == "" and table["v03"]["note"] == ""
    assert table["v01"]["result"] == "pass" and table["v03"]["result"] == "pass"


def test_a_class_from_a_scenario_flies_each_start_heading(tmp_path):
    """Two variants of the light aircraft's circuit cut two seconds after the alignment, the
    second turned by 90 deg: two flights, whose truths start 90 deg apart in heading (psi
    toward West)."""
    out = tmp_path / "class"
    args = ["class", "c172p-circuit", "--students", "2", "--heading-step-deg", "90"]
    assert cli.main([*args, "--duration-s", "2", "--out", str(out)]) == 0
    rows = roster_rows(out)
    assert [(r["run"], r["heading_deg"]) for r in rows] == [
        ("runs/c172p-circuit-hdg246", "246"),
        ("runs/c172p-circuit-hdg336", "336"),
    ]
    psi = [tables.read_csv(out / "key" / r["run"] / "truth.csv")["psi_deg"].iloc[0] for r in rows]
    assert psi == pytest.approx([-246.0 + 360.0, -336.0 + 360.0], abs=0.01)
