"""``compare`` (issue 4): results of one flight side by side, results of different flights
refused. The flight is an ideal stationary log made from eq. 2.1; navigated with Somigliana's
gravity instead, its vertical error follows the closed form of the unstable vertical channel."""

import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from units import CM

import ins_sim
from ins_sim import cli
from ins_sim.constants import WGS84_A_M
from ins_sim.files import tables
from ins_sim.nav.earth import gravity_manual_mps2, gravity_somigliana_mps2

LAT_DEG, ALT_M, DURATION_S, ALIGN_S = 55.7, 150.0, 300.0, 180.0
NAV_CSV_PRECISION = 1e-4
"""Largest rounding of nav.csv in any column's unit (alt_m to 4 decimals)."""
pytestmark = pytest.mark.xdist_group("compare")


@pytest.fixture(scope="module")
def run(tmp_path_factory, make_run):
    path = make_run(tmp_path_factory.mktemp("flight") / "rest", alt_m=ALT_M, duration_s=DURATION_S)
    assert cli.main(["navigate", str(path), "--no-report"]) == 0
    assert (
        cli.main(
            ["navigate", str(path), "--gravity", "somigliana", "--name", "somi", "--no-report"]
        )
        == 0
    )
    return path


def test_two_results_of_one_flight(run, tmp_path, capsys):
    out = tmp_path / "cmp"
    capsys.readouterr()
    assert cli.main(["compare", str(run), str(run / "nav-somi.csv"), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "manual, gravity manual" in printed and "somi" in printed
    for name in ("compare.html", "compare.png", "compare.json"):
        assert (out / name).is_file(), name
    assert (out / "compare.png").read_bytes()[:4] == b"\x89PNG"
    page = (out / "compare.html").read_text()
    assert "<table>" in page and "somigliana" in page and "data:image/png;base64," in page
    results = json.loads((out / "compare.json").read_text())["results"]
    assert [r["label"] for r in results] == ["manual, gravity manual", "somi"]
    for r, summary_name in zip(results, ("summary.json", "summary-somi.json")):
        saved = tables.read_json(run / summary_name)["errors"]
        for name, figures in r["errors"].items():  # nav.csv holds 1e-6 m/s, 1e-8 deg, 1e-4 m
            assert figures["max_abs"] == pytest.approx(
                saved[name]["max_abs"], abs=NAV_CSV_PRECISION
            ), name
            assert figures["at_marks"] == pytest.approx(
                saved[name]["at_marks"], abs=NAV_CSV_PRECISION
            ), name


def test_vertical_error_follows_the_closed_form(run, tmp_path):
    """dh'' = dg + k^2 dh with dg = g_manual - g_somigliana at the start and k^2 = 2g/a (the
    height term of either formula): dh = dg/k^2 (cosh kt - 1) (manual 4.3, vertical channel)."""
    out = tmp_path / "cmp"
    assert cli.main(["compare", str(run), str(run / "nav-somi.csv"), "--out", str(out)]) == 0
    somi = json.loads((out / "compare.json").read_text())["results"][1]
    lat = math.radians(LAT_DEG)
    dg = gravity_manual_mps2(lat, ALT_M) - gravity_somigliana_mps2(lat, ALT_M)
    k = math.sqrt(2.0 * gravity_somigliana_mps2(lat, ALT_M) / WGS84_A_M)
    t = somi["nav_time_s"]
    expected = dg / k**2 * (math.cosh(k * t) - 1.0)
    assert abs(expected) > 10 * CM
    assert somi["errors"]["up_m"]["end"] == pytest.approx(expected, abs=1 * CM)


def test_log_scale_when_results_differ_by_more_than_100_times(run, tmp_path):
    """The ideal navigation stays within millimetres of the truth; Somigliana's gravity on the
    log made from eq. 2.1 drifts decimetres up: where the peaks differ by more than 100 times
    the panel reads on a log scale, unless --no-log; --log puts every panel on one."""
    out = tmp_path / "cmp"
    assert cli.main(["compare", str(run), str(run / "nav-somi.csv"), "--out", str(out)]) == 0
    results = json.loads((out / "compare.json").read_text())["results"]
    page = (out / "compare.html").read_text()
    for column, title in (("up_m", "Vertical position error"), ("psi_arcmin", "Heading error")):
        peaks = sorted(r["errors"][column]["max_abs"] for r in results)
        logged = peaks[0] == 0.0 < peaks[1] or peaks[1] > 100.0 * peaks[0]
        listed = re.search(r"Panels on a log scale \(magnitudes\): ([^;]*);", page)
        assert (listed is not None and title in listed.group(1)) == logged, (column, peaks)
    assert "time from the first start" not in page
    assert (
        cli.main(["compare", str(run), str(run / "nav-somi.csv"), "--out", str(out), "--no-log"])
        == 0
    )
    assert "Panels on a log scale" not in (out / "compare.html").read_text()
    assert (
        cli.main(["compare", str(run), str(run / "nav-somi.csv"), "--out", str(out), "--log"]) == 0
    )
    listed = re.search(
        r"Panels on a log scale \(magnitudes\): ([^;]*);", (out / "compare.html").read_text()
    )
    assert listed.group(1).count(",") == 3  # all four panels


def test_labels(run, tmp_path, capsys):
    out = tmp_path / "cmp"
    assert (
        cli.main(
            [
                "compare",
                str(run / "nav.csv"),
                str(run / "nav-somi.csv"),
                "--labels",
                "eq. 2.1",
                "WGS-84",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert [r["label"] for r in json.loads((out / "compare.json").read_text())["results"]] == [
        "eq. 2.1",
        "WGS-84",
    ]
    assert (
        cli.main(
            ["compare", str(run), str(run / "nav-somi.csv"), "--labels", "one", "--out", str(out)]
        )
        == 2
    )
    assert "--labels: 1 labels for 2 results" in capsys.readouterr().err


def table_cells(line):
    """The cells of a line of compare's printed table: columns stand two blanks apart or more
    (a cell holds single blanks at most: "manual, gravity manual")."""
    return re.split(r" {2,}", line.strip())


def shown(cell, value):
    """True when a printed table cell is ``value`` rounded for display: 3 decimals, or 3
    significant digits in exponent form (half a unit of the last digit either way)."""
    x = float(cell)
    if "e" in cell:
        return abs(x - value) <= 0.5e-2 * abs(x) * 1.0001
    return abs(x - value) <= 0.5e-3 * 1.0001


def test_a_copy_of_the_flight_is_the_same_flight(run, tmp_path, capsys):
    """A copy of the run is another truth.csv with the same rows: compare takes the two for one
    flight, and what it writes and prints is the comparison of the two results, each as it
    scores on its own against its own truth (ins_sim.score): compare.json's errors are those
    numbers exactly, and each line of the table shows them (end, peak and RMS of the
    horizontal error, the vertical end and peak, |dV| and heading peaks, and the drift rate
    recomputed here as the horizontal end over the navigation time)."""
    copy = tmp_path / "copy"
    shutil.copytree(run, copy)
    out = tmp_path / "cmp"
    capsys.readouterr()
    assert cli.main(["compare", str(run), str(copy / "nav-somi.csv"), "--out", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    alone = [
        ins_sim.score(run, run / "nav.csv").summary,
        ins_sim.score(copy, copy / "nav-somi.csv").summary,
    ]
    # the two results are told apart: Somigliana's gravity on a log of eq. 2.1 climbs away
    assert abs(alone[1]["errors"]["up_m"]["end"] - alone[0]["errors"]["up_m"]["end"]) > 10 * CM

    results = json.loads((out / "compare.json").read_text())["results"]
    assert [r["label"] for r in results] == ["manual, gravity manual", "somi"]
    assert [Path(r["nav_csv"]) for r in results] == [run / "nav.csv", copy / "nav-somi.csv"]
    assert [Path(r["truth_csv"]) for r in results] == [run / "truth.csv", copy / "truth.csv"]
    for r, s in zip(results, alone):
        assert r["samples"] == s["samples"] and r["nav_time_s"] == s["nav_time_s"]
        assert r["errors"] == s["errors"]  # the same floats: JSON keeps them exactly

    header = printed.index(next(line for line in printed if line.startswith("result ")))
    assert printed[header - 1].startswith("2 results of ")
    rows = printed[header + 1 : header + 3]
    written = ", ".join(str(out / name) for name in ("compare.html", "compare.png", "compare.json"))
    assert printed[header + 3 :] == [f"wrote {written}"]
    for line, label, gravity, s in zip(
        rows, ("manual, gravity manual", "somi"), ("manual", "somigliana"), alone
    ):
        cells = table_cells(line)
        assert cells[:4] == [label, "manual", gravity, f"{s['nav_time_s']:g}"], line
        e = s["errors"]
        rate_mps = e["horizontal_m"]["end"] / s["nav_time_s"]
        expected = [
            e["horizontal_m"]["end"],
            e["horizontal_m"]["max_abs"],
            e["horizontal_m"]["rms"],
            e["up_m"]["end"],
            e["up_m"]["max_abs"],
            e["velocity_mps"]["max_abs"],
            e["psi_arcmin"]["max_abs"],
            rate_mps * 3600.0 / 1000.0,  # km/h
            rate_mps * 3600.0 / 1852.0,  # international nautical miles per hour
        ]
        assert len(cells) == 4 + len(expected), line
        for cell, value in zip(cells[4:], expected):
            assert shown(cell, value), (line, cell, value)


def refused(args, capsys, out):
    capsys.readouterr()
    assert cli.main(["compare", *map(str, args), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ins_sim: ") and err.count("\n") == 1
    assert not out.exists()
    return err


def test_a_flight_elsewhere_is_refused(run, tmp_path, capsys, make_run):
    other = make_run(tmp_path / "south", lat_deg=45.0, alt_m=ALT_M, duration_s=DURATION_S)
    assert cli.main(["navigate", str(other), "--no-report"]) == 0
    err = refused([run, other], capsys, tmp_path / "cmp")
    assert "different flights" in err and "start" in err and "45.0" in err


def test_a_different_truth_is_refused_without_run_json(run, tmp_path, capsys, make_run):
    other = make_run(tmp_path / "longer", duration_s=DURATION_S + 10.0, alt_m=ALT_M)
    assert cli.main(["navigate", str(other), "--no-report"]) == 0
    (other / "run.json").unlink()
    err = refused([run, other], capsys, tmp_path / "cmp")
    assert "different flights" in err and "truth" in err


def test_another_time_base_is_refused(run, tmp_path, capsys):
    copy = tmp_path / "copy"
    shutil.copytree(run, copy)
    nav = tables.read_csv(copy / "nav.csv")
    nav["t_s"] = np.round(nav["t_s"] + 0.005, 4)
    tables.write_csv(copy / "nav-late.csv", nav)
    err = refused([run, copy / "nav-late.csv"], capsys, tmp_path / "cmp")
    assert "no common sample time" in err


def test_one_result_or_a_missing_truth_is_refused(run, tmp_path, capsys):
    assert "two results or more" in refused([run], capsys, tmp_path / "cmp")
    lone = tmp_path / "lone"
    lone.mkdir()
    shutil.copy(run / "nav.csv", lone / "nav.csv")
    assert "no truth" in refused([run, lone], capsys, tmp_path / "cmp")


def test_a_result_written_elsewhere_finds_its_truth(run, tmp_path):
    elsewhere = tmp_path / "results"
    assert (
        cli.main(["navigate", str(run), "--out", str(elsewhere), "--name", "away", "--no-report"])
        == 0
    )
    truth_csv = tables.read_json(elsewhere / "summary-away.json")["truth_csv"]
    assert not Path(truth_csv).is_absolute() and (elsewhere / truth_csv).samefile(run / "truth.csv")
    assert (
        cli.main(
            ["compare", str(run), str(elsewhere / "nav-away.csv"), "--out", str(tmp_path / "cmp")]
        )
        == 0
    )
