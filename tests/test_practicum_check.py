"""A hand-out that stands alone (no JSBSim: a stationary run made from the formulas):
``navigate HANDOUT/`` reads start.txt and navigates exactly as the student typing its four
numbers by hand would; a start.txt that is not ``key = number`` is refused naming its line;
``check HANDOUT/ FILE`` says ready for the project's own trajectory and names what is wrong
(rows missing, a first row off the start point, radians, a time off the log) in files the
test makes from it; the hand-out carries docs/algorithms.md and conventions.md byte for byte
and a README that names the equations."""

from pathlib import Path

import numpy as np
import pytest

from ins_sim.files import tables

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def handout(tmp_path_factory, make_run):
    """(run directory, hand-out folder) of 260 s at rest (180 s of alignment)."""
    from ins_sim.practicum.handout import write_handout

    base = tmp_path_factory.mktemp("handout")
    run = make_run(base / "run", lat_deg=55.97, lon_deg=37.41, alt_m=191.0, duration_s=260.0)
    folder = base / "ho"
    write_handout(run, folder)
    return run, folder


def start_values(folder):
    """start.txt read by the test itself: {key: the number as written}."""
    values = {}
    for line in (folder / "start.txt").read_text(encoding="utf-8").splitlines():
        if line and not line.startswith("#"):
            key, value = (part.strip() for part in line.split("="))
            values[key] = value
    return values


def copy_handout(folder, to, start_text=None):
    """A copy of the hand-out's imu.txt and start.txt (``start_text`` in its place)."""
    to.mkdir()
    (to / "imu.txt").write_bytes((folder / "imu.txt").read_bytes())
    text = (folder / "start.txt").read_text() if start_text is None else start_text
    (to / "start.txt").write_text(text, encoding="utf-8")
    return to


def test_navigate_a_handout_reads_start_txt(handout, tmp_path, run_cli):
    _, folder = handout
    mine = copy_handout(folder, tmp_path / "mine")
    status, out, err = run_cli("navigate", mine)
    assert status == 0 and out.startswith(f"navigated {mine / 'imu.txt'}: "), err
    by_hand = tmp_path / "by-hand"
    by_hand.mkdir()
    (by_hand / "imu.txt").write_bytes((folder / "imu.txt").read_bytes())
    v = start_values(folder)
    status, _, err = run_cli(
        "navigate",
        by_hand / "imu.txt",
        "--lat-deg",
        v["lat_deg"],
        "--lon-deg",
        v["lon_deg"],
        "--alt-m",
        v["alt_m"],
        "--align-s",
        v["align_s"],
    )
    assert status == 0, err
    assert (mine / "nav.csv").read_bytes() == (by_hand / "nav.csv").read_bytes()
    first = tables.read_csv(mine / "nav.csv").iloc[0]
    assert f"{first['t_s']:.4f}" == v["nav_start_s"]


@pytest.mark.parametrize(
    "edit,said",
    [
        (lambda t: t.replace("alt_m = ", "alt_m: "), "start.txt:7: expected 'key = number'"),
        (lambda t: t.replace("alt_m = ", "alt_m = 1,"), "start.txt:7: key alt_m: expected a"),
        (lambda t: t + "lat_deg = 1.0\n", "start.txt:14: key lat_deg given again (first on line 3"),
        (lambda t: t.replace("rate_hz = 100", "rate = 100"), "start.txt:13: expected 'key = "),
        (lambda t: t.replace("lat_deg = ", "lat_deg = 9"), "start.txt:3: key lat_deg: 9"),
        (lambda t: t.split("rate_hz")[0], "start.txt: missing key rate_hz"),
    ],
    ids=["colon", "comma", "twice", "unknown", "range", "missing"],
)
def test_a_bad_start_txt_is_refused_naming_its_line(handout, tmp_path, run_cli, edit, said):
    _, folder = handout
    mine = copy_handout(folder, tmp_path / "mine", edit((folder / "start.txt").read_text()))
    status, out, err = run_cli("navigate", mine)
    assert status == 2 and out == "" and said in err, err
    assert not (mine / "nav.csv").exists()


def rows_of(folder, tmp_path):
    """The project's navigation of the hand-out (navigate HANDOUT/) as a numpy array."""
    from ins_sim import api

    navigated = api.navigate(folder, out=tmp_path / "nav", write=True, report=False)
    return tables.read_csv(navigated.written[0])[list(tables.NAV_COLUMNS)].to_numpy()


def write(path, rows, decimals=10):
    path.write_text(
        "t lat lon h\n" + "".join(" ".join(f"{x:.{decimals}f}" for x in r) + "\n" for r in rows)
    )
    return path


def test_check_says_ready_and_names_what_is_wrong(handout, tmp_path, run_cli):
    _, folder = handout
    rows = rows_of(folder, tmp_path)
    nav_start_s = float(start_values(folder)["nav_start_s"])
    good = write(tmp_path / "good.txt", rows)
    status, out, _ = run_cli("check", folder, good)
    assert status == 0
    assert out.splitlines()[-1].startswith("ready to hand in")
    assert f"first row of navigation (t = {nav_start_s:.2f} s): 0.000 m from the start" in out

    cut = rows[rows[:, 0] <= nav_start_s + 30.0]
    status, out, _ = run_cli("check", folder, write(tmp_path / "cut.txt", cut))
    gap_s = rows[-1, 0] - cut[-1, 0]
    assert status == 1
    assert out.splitlines()[-1] == (
        f"NOT READY: no row from t = {cut[-1, 0]:.2f} to {rows[-1, 0]:.2f} s ({gap_s:.2f} s; the "
        "criterion coverage allows 10 s)"
    )

    off = rows.copy()
    off[:, 3] += 5.0  # every height 5 m up, the first row too
    status, out, _ = run_cli("check", folder, write(tmp_path / "off.txt", off))
    assert status == 1 and "NOT READY: the first row of navigation is 5.000 m from" in out

    radians = rows.copy()
    radians[:, 1:3] = np.radians(radians[:, 1:3])
    status, out, err = run_cli("check", folder, write(tmp_path / "rad.txt", radians))
    assert status == 2 and out == "" and "rad.txt:2: looks like radians" in err, err

    shifted = rows.copy()
    shifted[5, 0] += 0.003
    status, _, err = run_cli("check", folder, write(tmp_path / "t.txt", shifted, decimals=4))
    assert status == 2 and "t.txt:7: t = " in err and "is not a sample time of the log" in err


def test_the_handout_carries_the_docs_and_names_the_equations(handout):
    _, folder = handout
    for name in ("algorithms.md", "conventions.md"):
        assert (folder / name).read_bytes() == (ROOT / "docs" / name).read_bytes()
    readme = (folder / "README.txt").read_text(encoding="utf-8")
    for said in (
        "3.4, 3.5  Poisson's equations",
        "3.14  the velocity equation",
        "3.7  the radii R_E, R_N",
        "ins-sim check FOLDER/ MY_TRAJECTORY.txt",
        "уравнения Пуассона",
    ):
        assert said in readme
    # the equations the README names are those algorithms.md writes out under those numbers
    algorithms = (folder / "algorithms.md").read_text(encoding="utf-8")
    for number in ("eq. 3.2", "eq. 3.3", "eq. 3.7", "eq. 3.15", "eqs. 3.4, 3.5", "eq. 3.12"):
        assert number in algorithms
