"""The report and the exported tracks of a real flight: ``navigate`` on the take-off writes
errors, summary and a self-contained report whose phases are the scenario's, with their
targets; ``export`` writes KML and GPX that independent readers (xml.etree, gpxpy) find on
the truth and the navigated track."""

import json
import shutil
import xml.etree.ElementTree as ET
from datetime import UTC, datetime

import gpxpy
import numpy as np
import pytest
import yaml
from flights import SCENARIOS, flown

from ins_sim import cli
from ins_sim.files import tables
from ins_sim.nav import geoid

pytestmark = pytest.mark.xdist_group("takeoff")
KML = "{http://www.opengis.net/kml/2.2}"
GPX = "{http://www.topografix.com/GPX/1/1}"
GX = "{http://www.google.com/kml/ext/2.2}"
WGS84_A_M, WGS84_E2 = 6378137.0, 6.69437999014e-3
ON_TRACK_M = 1.0
"""The issue's bound: every exported point within 1 m of its track, heights within 1 m."""


@pytest.fixture(scope="module")
def navigated(tmp_path_factory):
    """A copy of the take-off run, navigated once (report included), and what it printed."""
    _, run_dir = flown("takeoff")
    run = tmp_path_factory.mktemp("flight") / "takeoff"
    shutil.copytree(run_dir, run)
    return run


def local_m(lat_deg, lon_deg, lat0_deg, lon0_deg):
    """(north, east) metres from a reference on the WGS-84 ellipsoid, its radii of curvature
    at the reference (written here from the ellipsoid's definition, not the package's)."""
    phi = np.radians(lat0_deg)
    w = np.sqrt(1.0 - WGS84_E2 * np.sin(phi) ** 2)
    r_north = WGS84_A_M * (1.0 - WGS84_E2) / w**3
    r_east = WGS84_A_M / w
    north = np.radians(np.asarray(lat_deg) - lat0_deg) * r_north
    east = np.radians(np.asarray(lon_deg) - lon0_deg) * r_east * np.cos(phi)
    return north, east


def distance_to_polyline_m(track, line):
    """Largest distance (m, horizontal) of the samples of ``track`` (t, lat, lon) from the
    polyline ``line`` (t, lat, lon), each sample against the segment of its time."""
    t, lat, lon = track
    lt, llat, llon = line
    lat0, lon0 = llat[0], llon[0]
    n, e = local_m(lat, lon, lat0, lon0)
    ln, le = local_m(llat, llon, lat0, lon0)
    k = np.clip(np.searchsorted(lt, t, side="right") - 1, 0, len(lt) - 2)
    a = np.stack([ln[k], le[k]], axis=1)
    b = np.stack([ln[k + 1], le[k + 1]], axis=1)
    p = np.stack([n, e], axis=1)
    ab = b - a
    s = np.clip(np.sum((p - a) * ab, axis=1) / np.maximum(np.sum(ab * ab, axis=1), 1e-12), 0, 1)
    return float(np.max(np.linalg.norm(p - (a + s[:, None] * ab), axis=1)))


def test_navigate_reports_the_takeoff(navigated, capsys):
    run = navigated
    assert cli.main(["navigate", str(run), "--gravity", "jsbsim"]) == 0
    out = capsys.readouterr().out
    assert "horizontal drift rate" in out
    assert out.rstrip().endswith(f"open {run / 'report.html'}")
    assert "alignment's own latitude estimate, from the sensors alone" in out
    errors = tables.read_csv(run / "errors.csv", required=("t_s", "horizontal_m", "psi_arcmin"))
    nav = tables.read_csv(run / "nav.csv")
    assert len(errors) == len(nav)
    summary = json.loads((run / "summary.json").read_text())
    # The round trip's own bound (test_fly_roundtrip.py): metres, not kilometres.
    assert summary["errors"]["horizontal_m"]["end"] < 10.0
    assert summary["drift_rate_kn"] == pytest.approx(
        summary["drift_rate_mps"] * 3600 / 1852, rel=1e-12
    )
    html = (run / "report.html").read_text()
    assert "http://" not in html and "https://" not in html and "data:image/png;base64," in html
    scenario = yaml.safe_load((SCENARIOS / "takeoff.yaml").read_text())
    for phase in scenario["phases"]:
        assert f"<td>{phase['name']}</td><td>{phase['kind']}</td>" in html
    takeoff = scenario["phases"][0]
    assert f"until {takeoff['until_agl_m']:g} m above the runway" in html
    liftoff_s = json.loads((run / "run.json").read_text())["liftoff"]["t_s"]
    assert f"t = {liftoff_s:.2f} s" in html and "lift-off" in html
    assert (run / "report.png").stat().st_size > 50_000


def test_export_kml_tracks_play_in_time_on_the_tracks(navigated, tmp_path):
    """Each track a gx:Track: its whens are EPOCH + the samples' times (increasing, the first
    and last samples among them, one a second), each gx:coord within 1 m of its sample
    horizontally, its height the sample's above the ellipsoid less the EGM96 undulation (about
    15 m there), altitudeMode absolute, the geoid named in the file."""
    run = navigated
    if not (run / "nav.csv").exists():
        assert cli.main(["navigate", str(run), "--gravity", "jsbsim", "--no-report"]) == 0
    out = tmp_path / "takeoff.kml"
    assert cli.main(["export", str(run), "--kml", str(out)]) == 0
    root = ET.parse(out).getroot()
    assert root.tag == f"{KML}kml"
    assert "EGM96 geoid" in root.find(f"{KML}Document/{KML}description").text
    placemarks = {p.find(f"{KML}name").text: p for p in root.iter(f"{KML}Placemark")}
    assert {"truth", "navigation", "start", "lift-off", "end, truth"} <= set(placemarks)
    styles = {s.get("id"): s for s in root.iter(f"{KML}Style")}
    colours = {s.find(f"{KML}LineStyle/{KML}color").text for s in styles.values()}
    assert len(colours) == 2  # two styled lines, told apart
    epoch = datetime(2000, 1, 1, tzinfo=UTC)
    for label, csv in (("truth", "truth.csv"), ("navigation", "nav.csv")):
        placemark = placemarks[label]
        assert placemark.find(f"{KML}styleUrl").text.lstrip("#") in styles
        assert placemark.find(f"{KML}LineString") is None
        track_xml = placemark.find(f"{GX}Track")
        assert track_xml.find(f"{KML}altitudeMode").text == "absolute"
        whens = [datetime.fromisoformat(w.text) for w in track_xml.findall(f"{KML}when")]
        coords = np.array(
            [[float(v) for v in c.text.split()] for c in track_xml.findall(f"{GX}coord")]
        )
        assert len(whens) == len(coords)
        t = np.array([(w - epoch).total_seconds() for w in whens])
        assert np.all(np.diff(t) > 0), label
        track = tables.read_csv(run / csv)
        assert t[0] == pytest.approx(track["t_s"].iloc[0], abs=1e-6)
        assert t[-1] == pytest.approx(track["t_s"].iloc[-1], abs=1e-6)
        row = np.searchsorted(track["t_s"].to_numpy(), t - 1e-6)
        lat, lon, alt = (track[c].to_numpy()[row] for c in ("lat_deg", "lon_deg", "alt_m"))
        n, e = local_m(coords[:, 1], coords[:, 0], lat, lon)
        assert np.max(np.hypot(n, e)) < ON_TRACK_M, label
        undulation = geoid.undulation_m(lat, lon)
        assert np.all((undulation > 14.0) & (undulation < 16.0))
        assert np.max(np.abs(coords[:, 2] - (alt - undulation))) < 0.006, label  # cm rounding
        duration_s = track["t_s"].iloc[-1] - track["t_s"].iloc[0]
        assert duration_s + 1 <= len(coords) <= duration_s + 3, label  # one a second, sane


def test_export_gpx_tracks_have_times_and_heights(navigated, tmp_path):
    run = navigated
    if not (run / "nav.csv").exists():
        assert cli.main(["navigate", str(run), "--gravity", "jsbsim", "--no-report"]) == 0
    out = tmp_path / "takeoff.gpx"
    assert cli.main(["export", str(run), "--gpx", str(out)]) == 0
    parsed = gpxpy.parse(out.read_text())
    by_name = {t.name: t for t in parsed.tracks}
    assert set(by_name) == {"truth", "navigation"}
    epoch = datetime(2000, 1, 1, tzinfo=UTC)
    for label, csv in (("truth", "truth.csv"), ("navigation", "nav.csv")):
        pts = by_name[label].segments[0].points
        track = tables.read_csv(run / csv)
        t = np.array([(p.time - epoch).total_seconds() for p in pts])
        assert np.all(np.diff(t) > 0), label
        assert t[0] == pytest.approx(track["t_s"].iloc[0], abs=1e-6)
        assert t[-1] == pytest.approx(track["t_s"].iloc[-1], abs=1e-6)
        row = np.searchsorted(track["t_s"].to_numpy(), t - 1e-6)
        n, e = local_m(
            [p.latitude for p in pts],
            [p.longitude for p in pts],
            track["lat_deg"].to_numpy()[row],
            track["lon_deg"].to_numpy()[row],
        )
        assert np.max(np.hypot(n, e)) < ON_TRACK_M, label
        heights = np.array([p.elevation for p in pts])
        above_geoid = track["alt_m"].to_numpy()[row] - geoid.undulation_m(
            track["lat_deg"].to_numpy()[row], track["lon_deg"].to_numpy()[row]
        )
        assert np.max(np.abs(heights - above_geoid)) < 0.006, label  # ele above the geoid
        full = (track["t_s"].to_numpy(), track["lat_deg"].to_numpy(), track["lon_deg"].to_numpy())
        line = (t, np.array([p.latitude for p in pts]), np.array([p.longitude for p in pts]))
        assert distance_to_polyline_m(full, line) < ON_TRACK_M, label
    names = [w.name for w in parsed.waypoints]
    assert names[:2] == ["start", "lift-off"]
    # the same file read without gpxpy: GPX 1.1's namespace and one trkpt per point
    root = ET.parse(out).getroot()
    assert root.tag == f"{GPX}gpx" and root.get("version") == "1.1"
    assert len(root.findall(f"{GPX}trk/{GPX}trkseg/{GPX}trkpt")) == sum(
        len(t.segments[0].points) for t in parsed.tracks
    )


def test_export_refuses_bad_input_in_one_line(navigated, tmp_path, capsys):
    capsys.readouterr()
    for args, said in (
        ([str(navigated)], "give --kml FILE or --gpx FILE"),
        ([str(tmp_path / "none"), "--kml", str(tmp_path / "x.kml")], "not a run directory"),
        ([str(navigated), "--nav", "nope", "--gpx", str(tmp_path / "x.gpx")], "nav-nope.csv"),
    ):
        assert cli.main(["export", *args]) == 2
        err = capsys.readouterr().err
        assert err.startswith("ins_sim: ") and err.count("\n") == 1 and said in err, err
    assert not (tmp_path / "x.kml").exists() and not (tmp_path / "x.gpx").exists()
