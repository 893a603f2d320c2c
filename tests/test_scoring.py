"""Errors against truth and their summary (issue 4), on hand-made truth/navigation pairs whose
errors are known by construction, checked against an independent ECEF distance and against
direct numpy computations of the summary's figures."""

import math

import numpy as np
import pandas as pd
import pytest
from circle import circle_truth
from units import ARCMIN, ARCSEC, MM

from ins_sim.files import tables
from ins_sim.nav.earth import position_errors_m
from ins_sim.report import text
from ins_sim.scoring import nav_errors

UM = 1e-6
WGS84_A = 6378137.0  # NIMA TR8350.2 table 3.1, written out again
WGS84_E2 = 6.69437999014e-3
LAT_DEG, LON_DEG, ALT_M = 55.7, 37.6, 3000.0


def radii(lat_rad):
    """R_E, R_N (eq. 3.7), written out again."""
    w = 1.0 - WGS84_E2 * np.sin(lat_rad) ** 2
    return WGS84_A / np.sqrt(w), WGS84_A * (1.0 - WGS84_E2) / w**1.5


def ecef(lat_deg, lon_deg, alt_m):
    """Geodetic to Earth-centred Cartesian coordinates (textbook, e.g. Groves eq. 2.112)."""
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * np.sin(lat) ** 2)
    return np.stack(
        [
            (n + alt_m) * np.cos(lat) * np.cos(lon),
            (n + alt_m) * np.cos(lat) * np.sin(lon),
            (n * (1.0 - WGS84_E2) + alt_m) * np.sin(lat),
        ],
        axis=-1,
    )


@pytest.fixture(scope="module")
def track():
    """Two minutes of a constant-speed circle of 1 km radius at 100 m/s: the heading turns
    through +-180 deg every 63 s."""
    return circle_truth(LAT_DEG, LON_DEG, ALT_M, 1000.0, 100.0, 120.0, t0_s=200.0)


def shifted(truth, north_m=0.0, east_m=0.0, up_m=0.0, dpsi_deg=0.0):
    """Navigation = truth moved by metres along the true North, East, Up and turned in heading."""
    nav = truth.drop(columns="phase").copy()
    lat = np.radians(truth["lat_deg"].to_numpy())
    r_east, r_north = radii(lat)
    h = truth["alt_m"].to_numpy()
    nav["lat_deg"] += np.degrees(north_m / (r_north + h))
    nav["lon_deg"] += np.degrees(east_m / ((r_east + h) * np.cos(lat)))
    nav["alt_m"] += up_m
    nav["psi_deg"] = (nav["psi_deg"] + dpsi_deg + 180.0) % 360.0 - 180.0
    return nav


def test_known_offsets_come_out_exactly(track):
    psi = track["psi_deg"].to_numpy()
    assert psi.max() > 179.9 and psi.min() < -179.9, "the track must cross the heading's wrap"
    arcmin_deg = 1.0 / 60.0
    err = nav_errors.errors(track, shifted(track, north_m=10.0, up_m=5.0, dpsi_deg=arcmin_deg))
    assert len(err) == len(track)
    np.testing.assert_allclose(err["north_m"], 10.0, atol=UM)
    np.testing.assert_allclose(err["east_m"], 0.0, atol=UM)
    np.testing.assert_allclose(err["up_m"], 5.0, atol=UM)
    np.testing.assert_allclose(err["horizontal_m"], 10.0, atol=UM)
    np.testing.assert_allclose(err["psi_arcmin"] * ARCMIN, ARCMIN, atol=1e-6 * ARCSEC)
    np.testing.assert_allclose(err[["theta_arcmin", "gamma_arcmin", "velocity_mps"]], 0.0, atol=0.0)
    np.testing.assert_allclose(err["nav_time_s"], track["t_s"] - track["t_s"].iloc[0], atol=1e-9)


def test_heading_error_of_either_sign_across_the_wrap(track):
    err = nav_errors.errors(track, shifted(track, dpsi_deg=-1.0 / 60.0))
    np.testing.assert_allclose(err["psi_arcmin"] * ARCMIN, -ARCMIN, atol=1e-6 * ARCSEC)


def test_metres_agree_with_the_ecef_distance(track):
    """Horizontal offsets of 10 m North and 7 m East: the error's length equals the straight
    line between the two points (chord and arc differ by d^3/24R^2, 1e-12 m)."""
    nav = shifted(track, north_m=10.0, east_m=7.0)
    err = nav_errors.errors(track, nav)
    chord = np.linalg.norm(
        ecef(nav["lat_deg"], nav["lon_deg"], nav["alt_m"])
        - ecef(track["lat_deg"], track["lon_deg"], track["alt_m"]),
        axis=1,
    )
    np.testing.assert_allclose(err["horizontal_m"], chord, atol=10 * UM)
    np.testing.assert_allclose(err["east_m"], 7.0, atol=UM)


def test_large_north_error_is_the_meridian_arc():
    """50 km and 300 km North: the arc by numerical integration of R_N(phi) + h (scipy)."""
    from scipy.integrate import quad

    for arc_m in (50e3, 300e3):
        lat2 = LAT_DEG + math.degrees(arc_m / 6.39e6)
        expected, _ = quad(
            lambda phi: radii(phi)[1] + ALT_M, math.radians(LAT_DEG), math.radians(lat2)
        )
        north, east, up = position_errors_m(LAT_DEG, LON_DEG, ALT_M, lat2, LON_DEG, ALT_M)
        assert north == pytest.approx(expected, abs=1 * MM) and east == 0.0 and up == 0.0


def test_longitude_difference_wraps_at_the_antimeridian():
    truth = pd.DataFrame({c: [0.0] for c in tables.NAV_COLUMNS})
    truth["lon_deg"] = 179.9999
    nav = truth.copy()
    nav["lon_deg"] = -179.9999
    err = nav_errors.errors(truth, nav)
    expected = math.radians(2e-4) * WGS84_A  # on the equator at h = 0: R_E = a
    assert err["east_m"].iloc[0] == pytest.approx(expected, abs=UM)


def test_only_common_sample_times_are_scored(track):
    nav = shifted(track, up_m=1.0).iloc[3000:].reset_index(drop=True)
    err = nav_errors.errors(track.iloc[:9000], nav)
    assert len(err) == 6000
    assert err["t_s"].iloc[0] == pytest.approx(track["t_s"].iloc[3000])
    assert err["nav_time_s"].iloc[0] == 0.0


def test_summary_matches_a_direct_computation():
    """Navigation running away North at 1 m/s with a vertical wobble: the figures by numpy.
    ``shifted`` moves North by dphi = n/(R_N + h) at the true latitude, which differs from the
    meridian arc by R_N' dphi^2 / 2, 0.1 mm at 400 m: hence the millimetre tolerances."""
    truth = circle_truth(LAT_DEG, LON_DEG, ALT_M, 5000.0, 150.0, 400.0)
    tau = truth["t_s"].to_numpy() - truth["t_s"].iloc[0]
    up = 3.0 * np.sin(tau / 50.0)
    nav = shifted(truth, north_m=1.0 * tau, up_m=up)
    nav["v_up_mps"] += 0.01
    summary = nav_errors.summarise(nav_errors.errors(truth, nav))
    e = summary["errors"]
    assert summary["samples"] == len(truth)
    assert summary["nav_time_s"] == pytest.approx(tau[-1], abs=1e-9)
    assert summary["marks_s"] == [60.0, 300.0]  # a 400 s run reaches 1 and 5 min only
    assert e["horizontal_m"]["end"] == pytest.approx(tau[-1], abs=MM)
    assert e["horizontal_m"]["max_abs"] == pytest.approx(tau[-1], abs=MM)
    assert e["horizontal_m"]["rms"] == pytest.approx(np.sqrt(np.mean(tau**2)), abs=MM)
    assert e["horizontal_m"]["at_marks"] == pytest.approx([60.0, 300.0], abs=MM)
    assert e["up_m"]["max_abs"] == pytest.approx(np.max(np.abs(up)), abs=UM)
    assert e["up_m"]["rms"] == pytest.approx(np.sqrt(np.mean(up**2)), abs=UM)
    assert e["up_m"]["at_marks"] == pytest.approx(
        [3.0 * math.sin(60 / 50), 3.0 * math.sin(300 / 50)], abs=UM
    )
    assert e["velocity_mps"]["rms"] == pytest.approx(0.01, abs=1e-12)
    assert summary["drift_rate_mps"] == pytest.approx(1.0, abs=MM / tau[-1])
    assert summary["drift_rate_kmph"] == pytest.approx(3.6, abs=1e-5)
    assert summary["drift_rate_kn"] == pytest.approx(3600.0 / 1852.0, abs=1e-5)
    kmph, nmiph = nav_errors.drift_rates(1.0)
    assert kmph == pytest.approx(3.6, abs=1e-12)  # 1 m/s = 3.6 km/h
    assert nmiph == pytest.approx(3600.0 / 1852.0, abs=1e-12)  # international nautical mile


def test_marks_of_a_one_hour_run():
    hour = np.arange(360_000) / 100.0  # last state at 3599.99 s
    assert list(nav_errors.mark_indices(hour)) == [60.0, 300.0, 600.0, 1800.0, 3600.0]
    assert nav_errors.mark_indices(hour)[3600.0] == 359_999
    assert nav_errors.mark_indices(hour)[60.0] == 6000
    assert list(nav_errors.mark_indices(hour[:359_000])) == [60.0, 300.0, 600.0, 1800.0]


def test_diverged_navigation_gives_strict_json(track):
    nav = shifted(track)
    nav.loc[100:, "alt_m"] = np.nan
    summary = nav_errors.summarise(nav_errors.errors(track, nav))
    assert summary["errors"]["up_m"]["end"] is None
    tables.json_bytes(summary)  # raises on NaN


def test_errors_csv_keeps_its_precision(track, tmp_path):
    err = nav_errors.errors(track, shifted(track, north_m=10.0, up_m=5.0, dpsi_deg=1.0 / 60.0))
    tables.write_csv(tmp_path / "errors.csv", err, nav_errors.ERROR_DECIMALS)
    back = tables.read_csv(tmp_path / "errors.csv", required=nav_errors.ERROR_COLUMNS)
    assert list(back.columns) == list(nav_errors.ERROR_COLUMNS)
    np.testing.assert_allclose(back["north_m"], err["north_m"], atol=0.1 * MM)
    np.testing.assert_allclose(
        back["psi_arcmin"] * ARCMIN, err["psi_arcmin"] * ARCMIN, atol=0.01 * ARCSEC
    )


def test_a_quantity_has_one_number_format():
    """The issue's column of 9.11e-03 and 0.016: one fixed-point format that keeps two
    significant digits of the smallest (0.0091, 0.0160); decimals past six turn the whole
    quantity to exponent form; the same decimals for every cell, so the points line up."""
    show = text.formatter([9.11e-3, 0.016, None])
    assert [show(9.11e-3), show(0.016), show(None)] == ["0.0091", "0.0160", "-"]
    show = text.formatter([13.366, 6.683, 0.0])
    assert [show(13.366), show(0.0)] == ["13.366", "0.000"]
    show = text.formatter([2.5e-9, 1.0])
    assert [show(2.5e-9), show(1.0)] == ["2.5e-09", "1.0e+00"]
    for values in ([9.11e-3, 0.016], [123.4, 0.5, 0.05], [1e-4, 3.0]):
        cells = [text.formatter(values)(v) for v in values]
        assert len({len(c.partition(".")[2]) for c in cells}) == 1  # one format
        assert all(float(c) == pytest.approx(v, rel=0.06) for c, v in zip(cells, values))


def test_summary_table_reads_in_display_units(track):
    summary = nav_errors.summarise(
        nav_errors.errors(track, shifted(track, north_m=10.0, dpsi_deg=1.0 / 60.0))
    )
    header, rows = text.table(summary)
    assert header[:5] == ["error", "unit", "end", "max |.|", "RMS"] and header[5:] == ["1 min"]
    by_name = {r[0]: r for r in rows}
    assert by_name["horizontal position"][1:5] == ["m", "10.000", "10.000", "10.000"]
    assert by_name["heading psi"][1:5] == ["arcmin", "1.000", "1.000", "1.000"]
    kmph = 10.0 / summary["nav_time_s"] * 3.6
    assert f"{kmph:.3f} km/h" in text.drift_line(summary)
