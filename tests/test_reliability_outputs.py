"""Issue 21, kind 2: one rule for output folders (files.outputs). The README promises that
nothing is lost without asking: a command replaces only what its manifest says it wrote, keeps
everything else (or refuses without --force, naming it), never writes over an input of the same
run, removes the temporaries a killed run left, and names the target in its messages."""

import errno
import os

import pytest

from ins_sim.exceptions import InputError
from ins_sim.files import outputs

DEAD_PID = 4_194_304
"""Above Linux's largest process id (pid_max is at most 2**22): no process has it."""


def one_line(err, *words):
    assert err.count("\n") == 1 and err.startswith("ins_sim: "), err
    for word in words:
        assert word in err, (word, err)


def files_of(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def stale_temporary(beside):
    """A temporary of files.atomic's naming left by a killed process, beside ``beside``."""
    path = beside.parent / f".{beside.name}.{DEAD_PID}.x1y2.ins_sim-tmp"
    path.mkdir(parents=True)
    (path / "half-written").write_text("x")
    return path


@pytest.fixture
def rest(tmp_path, make_run):
    return make_run(tmp_path / "rest")


def test_making_a_class_again_keeps_the_teachers_folders(rest, tmp_path, run_cli):
    out = tmp_path / "class"
    assert run_cli("class", rest, "--students", "1", "--out", out)[0] == 0
    (out / "submissions").mkdir()
    (out / "submissions" / "student-01.txt").write_text("the student's work")
    (out / "grades").mkdir()
    (out / "grades" / "notes.txt").write_text("the teacher's notes")
    before = files_of(out)
    leftover = stale_temporary(out)
    status, printed, _ = run_cli("class", rest, "--students", "1", "--seed", "3", "--out", out)
    assert status == 0
    assert f"kept what {out} holds besides: grades/, submissions/" in printed
    assert files_of(out) == before
    assert (out / "submissions" / "student-01.txt").read_text() == "the student's work"
    assert not leftover.exists()


def test_a_handout_keeps_a_students_file_and_refuses_to_replace_one(rest, tmp_path, run_cli):
    out = tmp_path / "H"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    (out / "imu.txt").write_text("a log of my own")
    status, _, err = run_cli("handout", rest, "--out", out)
    assert status == 2
    one_line(err, f"{out}: holds files this command did not write and would replace: imu.txt")
    assert "--force" in err and "--out" in err
    assert (out / "imu.txt").read_text() == "a log of my own"
    status, printed, _ = run_cli("handout", rest, "--out", out, "--force")
    assert status == 0 and f"kept what {out} holds besides: notes.txt" in printed
    assert (out / "imu.txt").read_bytes() == (rest / "imu.txt").read_bytes()
    assert (out / "notes.txt").read_text() == "mine"
    # its own files now: a second hand-out replaces them without --force
    assert run_cli("handout", rest, "--out", out)[0] == 0


def test_a_handout_into_its_own_run_is_refused(rest, run_cli):
    before = (rest / "imu.txt").read_bytes()
    status, _, err = run_cli("handout", rest, "--out", rest)
    assert status == 2
    one_line(err, str(rest / "imu.txt"), "is an input of this command, never written over")
    assert (rest / "imu.txt").read_bytes() == before


def test_grading_again_keeps_extra_files_and_an_earlier_grade(rest, tmp_path, run_cli):
    trajectory = tmp_path / "t.txt"
    trajectory.write_text("t lat lon h\n180.0 55.7 37.6 150.0\n180.01 55.7 37.6 150.0\n")
    out = tmp_path / "g"
    assert run_cli("grade", rest, trajectory, "--out", out)[0] == 0
    (out / "remarks.txt").write_text("seen in class")
    grade_json = (out / "grade.json").read_bytes()
    trajectory.write_text("t lat lon h\n180.0 55.7 37.6 150.0\n180.01 55.7 37.6 160.0\n")
    status, _, err = run_cli("grade", rest, trajectory, "--out", out)
    assert status == 2
    one_line(err, f"{out}: holds an earlier grade", "--force")
    assert (out / "grade.json").read_bytes() == grade_json
    status, printed, _ = run_cli("grade", rest, trajectory, "--out", out, "--force")
    assert status == 0 and f"kept what {out} holds besides: remarks.txt" in printed
    assert (out / "remarks.txt").read_text() == "seen in class"
    assert (out / "grade.json").read_bytes() != grade_json


def test_export_never_writes_over_its_input_nor_one_file_twice(rest, tmp_path, run_cli):
    truth = (rest / "truth.csv").read_bytes()
    status, _, err = run_cli("export", rest, "--kml", rest / "truth.csv")
    assert status == 2
    one_line(err, str(rest / "truth.csv"), "is an input of this command, never written over")
    assert (rest / "truth.csv").read_bytes() == truth
    both = tmp_path / "track.xml"
    status, _, err = run_cli("export", rest, "--kml", both, "--gpx", both)
    assert status == 2 and not both.exists()
    one_line(err, str(both), "one file cannot be both")


def test_export_removes_a_killed_exports_temporary(rest, tmp_path, run_cli):
    kml = tmp_path / "out" / "track.kml"
    leftover = stale_temporary(kml)
    assert run_cli("export", rest, "--kml", kml)[0] == 0
    assert kml.is_file() and not leftover.exists()


def test_an_error_while_writing_names_the_target_not_the_temporary(tmp_path):
    target = tmp_path / "grades"
    with pytest.raises(OSError) as caught:
        with outputs.folder(target, "grade") as (staging, _):
            raise OSError(errno.ENOSPC, "No space left on device", str(staging / "a.csv"))
    assert caught.value.filename == str(target / "a.csv")
    assert not target.exists()
    assert [p for p in os.listdir(tmp_path) if "ins_sim-tmp" in p] == []
    with pytest.raises(InputError, match=f"^{target}/b.json: bad$"):
        with outputs.folder(target, "grade") as (staging, _):
            raise InputError(staging / "b.json", "bad")


def test_a_folder_written_whole_cleans_up_and_names_its_target(tmp_path):
    """atomic.directory (run directories, allan, montecarlo): a killed run's temporary beside
    the folder is removed, and an error while writing names the folder's file."""
    from ins_sim.files import atomic

    target = tmp_path / "allan-x"
    leftover = stale_temporary(target)
    with pytest.raises(OSError) as caught:
        with atomic.directory(target) as staging:
            assert not leftover.exists()
            raise OSError(errno.ENOSPC, "No space left on device", str(staging / "allan.csv"))
    assert caught.value.filename == str(target / "allan.csv") and not target.exists()


def test_allan_again_keeps_a_note_and_refuses_a_foreign_output(tmp_path, make_run, run_cli):
    run = make_run(tmp_path / "rest", duration_s=400.0)
    assert run_cli("corrupt", run, "--preset", "consumer", "--name", "c")[0] == 0
    out = run / "allan-c"
    assert run_cli("allan", run, "--imu", "c")[0] == 0
    (out / "notes.txt").write_text("mine")
    status, printed, _ = run_cli("allan", run, "--imu", "c")
    assert status == 0 and f"kept what {out} holds besides: notes.txt" in printed
    other = tmp_path / "other"
    other.mkdir()
    (other / "allan.png").write_text("my picture")
    status, _, err = run_cli("allan", run, "--imu", "c", "--out", other)
    assert status == 2
    one_line(err, "would replace: allan.png", "--force")
    assert (other / "allan.png").read_text() == "my picture"


@pytest.mark.parametrize(
    ("command", "file_name"),
    [
        (("navigate", "--name", "mine", "--no-report"), "nav-mine.csv"),
        (("navigate", "--name", "mine", "--no-report"), "report-mine.html"),
        (("gnss", "--name", "mine"), "gnss-mine.csv"),
        (("corrupt", "--preset", "consumer", "--name", "mine"), "imu-mine.txt"),
    ],
)
def test_the_writers_beside_a_runs_log_replace_only_their_own(rest, run_cli, command, file_name):
    """navigate, gnss and corrupt write into the run directory: a file at one of their paths
    that the run's records (a result's manifest, run.json's gnss.NAME or sensor_errors.NAME)
    do not list is a person's (a report-mine.html a --no-report run would remove as stale):
    refused in one line, kept, until --force; then the files are the command's own and a
    second run replaces them without it."""
    name, *flags = command
    (rest / file_name).write_text("a file of my own")
    before = files_of(rest)
    status, _, err = run_cli(name, rest, *flags)
    assert status == 2
    one_line(err, f"{rest}: holds {file_name}, not written by this command", "--name", "--force")
    assert files_of(rest) == before and (rest / file_name).read_text() == "a file of my own"
    assert run_cli(name, rest, *flags, "--force")[0] == 0
    assert not (rest / file_name).exists() or (rest / file_name).read_text() != "a file of my own"
    assert run_cli(name, rest, *flags)[0] == 0
