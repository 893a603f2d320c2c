"""Issue 21, kind 1: one intake for every file a person hands in (files.intake). The README
promises that bad input ends in one line naming the file and exit status 2: here a FIFO (which
would block a reader forever), a link out of a class's submissions folder, numbers beyond the
floats, settings nested or numbered past any real file, and run.json with keys of the wrong
type or control characters. Readers are fuzzed with hypothesis (roster, criteria, JSON)."""

import csv
import json
import os
import signal
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ins_sim.exceptions import InputError
from ins_sim.files import tables
from ins_sim.files.intake import MAX_DEPTH, MAX_NUMBER_CHARS, load_json, regular
from ins_sim.practicum import classroom
from ins_sim.practicum.criteria import load_criteria
from ins_sim.practicum.trajectory import read_trajectory


def one_line(err, *words):
    assert err.count("\n") == 1 and err.startswith("ins_sim: "), err
    for word in words:
        assert word in err, (word, err)


@pytest.fixture
def deadline():
    """A test that would block (a FIFO opened for reading) fails after 20 s instead."""

    def expired(signum, frame):
        raise TimeoutError("blocked: a reader opened a FIFO")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


@pytest.fixture
def rest(tmp_path, make_run):
    return make_run(tmp_path / "rest")


def trajectory_text(rows):
    return "t lat lon h\n" + "".join(" ".join(map(str, r)) + "\n" for r in rows)


@pytest.mark.parametrize("which", ["trajectory", "criteria"])
def test_a_fifo_handed_in_is_refused_without_waiting(rest, tmp_path, run_cli, deadline, which):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    good = tmp_path / "t.txt"
    good.write_text(trajectory_text([[180.0, 55.7, 37.6, 150.0]]))
    args = [rest, fifo] if which == "trajectory" else [rest, good, "--criteria", fifo]
    status, _, err = run_cli("grade", *args)
    assert status == 2
    one_line(err, str(fifo), "is a named pipe (FIFO), not a regular file")


def test_a_device_or_folder_is_named_for_what_it_is(tmp_path):
    with pytest.raises(InputError, match="is a character device"):
        regular("/dev/null")
    with pytest.raises(InputError, match="is a folder, not a file"):
        regular(tmp_path)
    (tmp_path / "dangling").symlink_to(tmp_path / "nowhere")
    with pytest.raises(InputError, match="symbolic link to a file that does not exist"):
        regular(tmp_path / "dangling")


def test_a_link_out_of_the_submissions_folder_is_not_graded(rest, tmp_path, run_cli):
    """A link to a classmate's file (here: a copy of the other student's own submission,
    outside the folder) and to a system file: neither is read, both are named."""
    out = tmp_path / "class"
    assert run_cli("class", rest, "--students", "2", "--out", out)[0] == 0
    elsewhere = tmp_path / "elsewhere.txt"
    elsewhere.write_text(trajectory_text([[180.0, 55.7, 37.6, 150.0]]))
    subs = tmp_path / "subs"
    subs.mkdir()
    (subs / "student-01.txt").symlink_to(elsewhere)
    (subs / "student-02.txt").symlink_to("/etc/passwd")
    status, out_text, _ = run_cli("grade", out, subs)
    assert status == 0
    with open(out / "grades" / "class-grades.csv", encoding="utf-8", newline="") as f:
        table = list(csv.DictReader(f))
    assert [r["result"] for r in table] == ["not graded", "not graded"]
    for row, target in zip(table, [elsewhere, Path("/etc/passwd")]):
        assert f"is a symbolic link to {target.resolve()}, outside {subs}" in row["note"]
    assert "root:" not in out_text


@pytest.mark.parametrize("field", ["1e999", "-1e400", "1" * 400])
def test_a_number_beyond_the_floats_is_refused_with_its_line(tmp_path, field):
    """float('1e999') is infinity: the height of such a row would pass every criterion."""
    path = tmp_path / "t.txt"
    path.write_text(trajectory_text([[180.0, 55.7, 37.6, 150.0], [180.01, 55.7, 37.6, field]]))
    with pytest.raises(InputError) as caught:
        read_trajectory(path)
    text = str(caught.value)
    assert text.startswith(f"{path}:3: column 4 ") and "\n" not in text
    if field.startswith(("1e", "-1e")):
        assert "beyond the floating-point numbers" in text


def test_a_bad_last_line_of_a_long_file_is_found_and_named(tmp_path):
    """The reader takes the file in blocks: a bad line at the end of 200 000 good rows is named
    with its number (the benchmark measures ten million rows)."""
    path = tmp_path / "t.txt"
    n = 200_000
    with open(path, "w") as f:
        f.write("t lat lon h\n")
        for k in range(n):
            f.write(f"{180 + k / 100:.2f} 55.7 37.6 150.0\n")
        f.write("x 55.7 37.6 150.0\n")
    with pytest.raises(InputError, match=rf"^{path}:{n + 2}: column 1 is not a number: 'x'$"):
        read_trajectory(path)


def test_a_bad_last_line_does_not_hide_an_earlier_one(tmp_path):
    """The last block is looked at first (to keep no rows of a file that will be refused), yet
    the message names the first bad line, as the line-by-line pass does."""
    path = tmp_path / "t.txt"
    rows = [f"{180 + k / 100:.2f} 55.7 37.6 150.0\n" for k in range(200_000)]
    rows[1234] = "181.00 55.7 37.6 1e999\n"
    rows[-1] = "x\n"
    path.write_text("".join(rows))
    with pytest.raises(InputError, match=rf"^{path}:1235: column 4 is beyond the float"):
        read_trajectory(path)


@pytest.mark.parametrize("bad", [1, 777, 5001, 9999])
def test_the_line_named_is_the_careful_passs(tmp_path, bad):
    """Blocks that pandas does not take are halved down to a small piece for the careful pass:
    the line named is the one the careful pass alone names, wherever it lies."""
    from ins_sim.practicum import trajectory

    path = tmp_path / "t.txt"
    rows = [f"{180 + k / 100:.2f},55.7,37.6,150.0\n" for k in range(10_000)]
    rows[bad] = rows[bad].replace(",150.0", ",150,0")
    path.write_text("".join(rows))
    with pytest.raises(InputError) as fast:
        read_trajectory(path)
    with pytest.raises(InputError) as careful:
        trajectory.careful(path, 1)
    assert str(fast.value) == str(careful.value)
    assert str(fast.value).startswith(f"{path}:{bad + 1}: ")


def nested(depth):
    return "[" * depth + "]" * depth


def test_deep_or_long_numbers_in_run_json_are_one_line(rest, run_cli):
    settings = (rest / "run.json").read_text()
    for text, words in [
        (nested(100_000), f"nested 100000 levels deep; at most {MAX_DEPTH}"),
        (settings.replace('"seed": null', '"seed": ' + "7" * 5000), "a number of 5000 characters"),
        (settings.replace('"align_s": 180.0', '"align_s": 1e999'), "beyond the floating-point"),
    ]:
        assert text != settings
        (rest / "run.json").write_text(text)
        status, _, err = run_cli("navigate", rest)
        assert status == 2
        one_line(err, str(rest / "run.json"), words)


def test_run_json_keys_are_typed_and_hold_no_control_characters(rest, run_cli):
    settings = (rest / "run.json").read_text()
    for old, new, words in [
        ('"rate_hz": 100.0', '"rate_hz": "fast"', "key imu.rate_hz should be a number, found"),
        ('"align_s": 180.0', '"align_s": [180]', "key align_s should be a number"),
        ('"start": {', '"start": 3, "x": {', "key start should be a mapping of keys"),
        ('"scenario": "', '"scenario": "\\u001b[2J', "key scenario: holds the control character"),
    ]:
        assert old in settings, old
        (rest / "run.json").write_text(settings.replace(old, new, 1))
        status, _, err = run_cli("navigate", rest)
        assert status == 2
        one_line(err, "run.json", words)
        assert "\x1b" not in err


@pytest.mark.parametrize(
    ("entry", "words"),
    [
        ("[1, 2]", "key gnss.gnss should be a mapping of keys, found [1, 2]"),
        ('{"file": "gnss.csv", "seed": "x"}', "key gnss.gnss.seed should be a whole number"),
        ('{"file": 3}', "key gnss.gnss.file should be a text, found 3"),
        (
            '{"file": "gnss.csv", "seed": 0, "settings": {"latency_s": [1]}}',
            "key gnss.gnss.settings.latency_s should be a number, found [1]",
        ),
        (
            '{"file": "gnss.csv", "seed": 0, "settings": {"outages": [[1, "a"]]}}',
            "key gnss.gnss.settings.outages[0][1] should be a number",
        ),
        (
            '{"file": "gnss.csv", "seed": 0}',
            "key gnss.gnss.settings should be a mapping of the receiver's settings, found None",
        ),
    ],
)
@pytest.mark.parametrize(
    "command",
    [("navigate", "--gnss", "gnss"), ("montecarlo", "--runs", "2", "--gnss-settings", "gnss")],
)
def test_run_json_gnss_records_are_typed(rest, run_cli, entry, words, command):
    """Every reader of gnss.NAME (navigate --gnss NAME, montecarlo --gnss-settings NAME) gets
    run.json's types checked: one line naming the key."""
    assert run_cli("gnss", rest)[0] == 0
    settings = json.loads((rest / "run.json").read_text())
    settings["gnss"]["gnss"] = json.loads(entry)
    (rest / "run.json").write_text(json.dumps(settings))
    name, *flags = command
    status, _, err = run_cli(name, rest, *flags)
    assert status == 2
    one_line(err, "run.json", words)


@pytest.mark.parametrize(
    ("errors", "words"),
    [
        (None, "key sensor_errors.t.errors should be a mapping of sensor-error settings"),
        ([1], "key sensor_errors.t.errors should be a mapping of keys, found [1]"),
        ({"gyro_arw_dprh": "lots"}, "key sensor_errors.t.errors.gyro_arw_dprh: expected 3"),
    ],
)
@pytest.mark.parametrize(
    "command", [("navigate", "--imu", "imu-t.txt", "--gnss", "gnss"), ("allan", "--imu", "t")]
)
def test_run_json_sensor_error_records_are_typed(rest, run_cli, errors, words, command):
    """The readers of sensor_errors.NAME (the filter's matched IMU model, allan) name the key."""
    assert run_cli("gnss", rest)[0] == 0
    assert run_cli("corrupt", rest, "--preset", "tactical", "--name", "t")[0] == 0
    settings = json.loads((rest / "run.json").read_text())
    if errors is None:
        del settings["sensor_errors"]["t"]["errors"]
    else:
        settings["sensor_errors"]["t"]["errors"] = errors
    (rest / "run.json").write_text(json.dumps(settings))
    name, *flags = command
    status, _, err = run_cli(name, rest, *flags)
    assert status == 2
    one_line(err, "run.json", words)


def test_deep_or_long_yaml_is_one_line(rest, tmp_path, run_cli):
    trajectory = tmp_path / "t.txt"
    trajectory.write_text(trajectory_text([[180.0, 55.7, 37.6, 150.0]]))
    criteria = tmp_path / "criteria.yaml"
    for text, words in [
        ("a: " + nested(5000), f"nested deeper than {MAX_DEPTH} levels"),
        ("a: " + "9" * 5000, f"a number of 5000 characters (at most {MAX_NUMBER_CHARS})"),
        ("a: 1.0e+999", "1.0e+999 is not a finite number"),
    ]:
        criteria.write_text(text)
        status, _, err = run_cli("grade", rest, trajectory, "--criteria", criteria)
        assert status == 2
        one_line(err, str(criteria), words)


# Fuzzing: every text either reads or is refused with one InputError line naming the file.

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
pieces = st.one_of(
    st.text(max_size=8),
    st.sampled_from(["[", "]", "{", "}", "1e999", "-1e400", "NaN", "Infinity", '"a":', ","]),
    st.sampled_from(["\x1b[2J", "\u202e", "\u200c", "\u200d", "\x00", "\r", "9" * 60]),
    st.integers().map(str),
    st.floats().map(repr),
)
documents = st.lists(pieces, max_size=30).map("".join)


def refused_in_one_line(exc, path):
    text = str(exc)
    assert text.startswith(str(path)) and "\n" not in text, text


@FUZZ
@given(documents)
def test_fuzz_json_reads_finite_values_or_refuses(text):
    try:
        value = load_json(text, "f.json")
    except InputError as exc:
        refused_in_one_line(exc, "f.json")
        return

    def finite(v):
        if isinstance(v, float):
            assert v == v and abs(v) != float("inf")
        elif isinstance(v, dict):
            any(map(finite, v.values()))
        elif isinstance(v, list):
            any(map(finite, v))

    finite(value)


@FUZZ
@given(st.lists(st.one_of(st.text(max_size=20), pieces), min_size=1, max_size=12))
def test_fuzz_roster_names_or_refuses(tmp_path_factory, names):
    path = tmp_path_factory.mktemp("roster") / "roster.txt"
    path.write_bytes("\n".join(names).encode("utf-8", "surrogatepass"))
    try:
        read = classroom.read_roster(path)
    except InputError as exc:
        refused_in_one_line(exc, path)
        return
    for name in read:
        assert classroom.name_problem(name) is None
        assert not any(c in name for c in "\x1b\x00\u202e\r")


@FUZZ
@given(
    st.lists(
        st.one_of(pieces, st.sampled_from(["\n", ": ", "- ", "  ", "margin_m", "criteria"])),
        max_size=30,
    ).map("".join)
)
def test_fuzz_criteria_reads_or_refuses(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("criteria") / "criteria.yaml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    try:
        load_criteria(path)
    except InputError as exc:
        refused_in_one_line(exc, path)


def test_csv_cells_keep_their_text_after_neutralising():
    for text in ["=HYPERLINK(x)", "+1+2", "@SUM(1)", "-x", "'q", "-1.5", "Иванов"]:
        assert tables.from_spreadsheet_cell(tables.spreadsheet_cell(text)) == text


@pytest.mark.parametrize("value", ["1e999", "1" * 60])
def test_a_start_point_beyond_the_floats_is_one_line(tmp_path, value):
    from ins_sim.files.start_file import read_start

    path = tmp_path / "start.txt"
    path.write_text(f"lat_deg = {value}\n")
    with pytest.raises(InputError, match=rf"^{path}:1: key lat_deg: .* no finite number"):
        read_start(path)
