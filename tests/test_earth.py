"""Earth model (docs/algorithms.md): radii (eq. 3.7), gravity of the manual (eq. 2.1), WGS-84
Somigliana gravity and JSBSim's J2 model, against values worked by hand from the formulas
and against published WGS-84 figures (NIMA TR8350.2, 3rd ed., tables 3.3 and 3.4)."""

import math

import numpy as np
import pytest
from units import MGAL, MM

from ins_sim import constants as c
from ins_sim.nav.earth import (
    earth_rate_enu_radps,
    gravity_enu_mps2,
    gravity_jsbsim_enu_mps2,
    gravity_manual_mps2,
    gravity_rows_enu_mps2,
    gravity_somigliana_mps2,
    radii_m,
    radii_of_m,
)

A = 6378137.0
E2 = 6.6943799901413e-3
POLAR_RADIUS_OF_CURVATURE_M = 6399593.6258  # TR8350.2 table 3.3, c = a^2/b
GAMMA_EQUATOR_MPS2 = 9.7803253359  # TR8350.2 table 3.4
GAMMA_POLE_MPS2 = 9.8321849378  # TR8350.2 table 3.4
B_WGS84_M = 6356752.3142  # TR8350.2 table 3.3


def test_radii_at_equator_45_and_pole():
    r_e, r_n = radii_m(0.0)
    assert r_e == pytest.approx(A, abs=MM)
    assert r_n == pytest.approx(A * (1 - E2), abs=MM)
    r_e, r_n = radii_m(math.radians(45.0))
    assert r_e == pytest.approx(A / math.sqrt(1 - E2 / 2), abs=MM)
    assert r_n == pytest.approx(A * (1 - E2) / (1 - E2 / 2) ** 1.5, abs=MM)
    r_e, r_n = radii_m(math.pi / 2)
    assert r_e == pytest.approx(POLAR_RADIUS_OF_CURVATURE_M, abs=0.1 * MM)
    assert r_n == pytest.approx(POLAR_RADIUS_OF_CURVATURE_M, abs=0.1 * MM)


def test_radii_vectorise():
    lat = np.radians([0.0, 45.0, 90.0])
    r_e, r_n = radii_m(lat)
    assert r_e.shape == (3,) and r_n[1] == radii_m(lat[1])[1]


def test_manual_gravity_by_hand():
    assert gravity_manual_mps2(0.0, 0.0) == pytest.approx(9.78030 - 14e-5, abs=1e-12)
    assert gravity_manual_mps2(math.pi / 2, 0.0) == pytest.approx(
        9.78030 * 1.005302 - 14e-5, abs=1e-12
    )
    assert gravity_manual_mps2(math.radians(45.0), 0.0) == pytest.approx(
        9.78030 * (1 + 5.302e-3 / 2 - 7e-6) - 14e-5, abs=1e-12
    )
    # free-air gradient 2 g_e / a = 3.07e-6 s^-2
    assert gravity_manual_mps2(0.0, 0.0) - gravity_manual_mps2(0.0, 1000.0) == pytest.approx(
        9.78030 * 2 * 1000.0 / A, rel=1e-12
    )


def test_somigliana_against_published_values():
    assert gravity_somigliana_mps2(0.0, 0.0) == pytest.approx(GAMMA_EQUATOR_MPS2, abs=1e-3 * MGAL)
    assert gravity_somigliana_mps2(math.pi / 2, 0.0) == pytest.approx(
        GAMMA_POLE_MPS2, abs=1e-3 * MGAL
    )
    # The other form of Somigliana's formula (TR8350.2 eq. 4-1, first line) at 45 deg.
    phi = math.radians(45.0)
    b = B_WGS84_M
    other = (
        A * GAMMA_EQUATOR_MPS2 * math.cos(phi) ** 2 + b * GAMMA_POLE_MPS2 * math.sin(phi) ** 2
    ) / math.sqrt(A**2 * math.cos(phi) ** 2 + b**2 * math.sin(phi) ** 2)
    assert gravity_somigliana_mps2(phi, 0.0) == pytest.approx(other, abs=1e-3 * MGAL)
    # free-air gradient about 0.3086 mGal/m at mid latitudes (TR8350.2 section 4)
    assert (
        gravity_somigliana_mps2(phi, 0.0) - gravity_somigliana_mps2(phi, 100.0)
    ) / 100.0 == pytest.approx(0.3086 * MGAL, rel=2e-3)


def test_jsbsim_gravity_at_equator_and_pole_by_hand():
    gm, j2, omega = 3.986004418e14, 1.08262982e-3, 7.292115e-5
    east, north, up = gravity_jsbsim_enu_mps2(0.0, 0.0)
    assert up == pytest.approx(-(gm / A**2 * (1 + 1.5 * j2) - omega**2 * A), abs=1e-6 * MGAL)
    assert north == pytest.approx(0.0, abs=1e-12) and east == 0.0
    b = 6356752.3142
    east, north, up = gravity_jsbsim_enu_mps2(math.pi / 2, 0.0)
    assert up == pytest.approx(-gm / b**2 * (1 - 3 * j2 * (A / b) ** 2), abs=1e-6 * MGAL)


def test_jsbsim_gravity_is_near_normal_gravity():
    # A J2 field misses the higher harmonics of the normal field: within 12 mGal of Somigliana,
    # and its plumb line within 1.5 arcsec of the ellipsoid normal, on the ground.
    for lat_deg in range(0, 90, 5):
        phi = math.radians(lat_deg)
        _east, north, up = gravity_jsbsim_enu_mps2(phi, 0.0)
        assert math.hypot(north, up) == pytest.approx(
            gravity_somigliana_mps2(phi, 0.0), abs=12 * MGAL
        )
        assert abs(north / up) < 1.5 * math.pi / 180 / 3600


def test_manual_gravity_is_weaker_than_jsbsims():
    # docs/algorithms.md: the manual's formula is 12-23 mGal weaker than JSBSim's on the ground.
    for lat_deg in (0.0, 30.0, 45.0, 55.7):
        phi = math.radians(lat_deg)
        _, north, up = gravity_jsbsim_enu_mps2(phi, 0.0)
        deficit = math.hypot(north, up) - gravity_manual_mps2(phi, 0.0)
        assert 12 * MGAL < deficit < 23 * MGAL


def test_gravity_selector():
    phi, h = math.radians(30.0), 500.0
    assert gravity_enu_mps2(0, phi, h) == (0.0, 0.0, -gravity_manual_mps2(phi, h))
    assert gravity_enu_mps2(1, phi, h) == (0.0, 0.0, -gravity_somigliana_mps2(phi, h))
    assert gravity_enu_mps2(2, phi, h) == gravity_jsbsim_enu_mps2(phi, h)


def test_earth_rate():
    # The manual's definition: 366.25 turns in 365.25 solar days. (7.2921159e-5, often quoted, is
    # the sidereal rate; the manual's own definition gives 7.2921154e-5, and the manual wins.)
    assert c.EARTH_RATE_RADPS == pytest.approx(2 * math.pi * 366.25 / 365.25 / 86400.0, rel=1e-15)
    assert c.EARTH_RATE_RADPS == pytest.approx(7.29211543e-5, abs=1e-13)
    u = earth_rate_enu_radps(math.radians(60.0))
    np.testing.assert_allclose(
        u, [0.0, c.EARTH_RATE_RADPS / 2, c.EARTH_RATE_RADPS * math.sqrt(3) / 2], rtol=1e-15
    )


def test_transport_rate_by_hand():
    from ins_sim.nav.earth import transport_rate_enu_radps

    omega = transport_rate_enu_radps(
        np.radians([0.0, 60.0]),
        np.array([1000.0, 0.0]),
        np.array([[0.0, 100.0, 5.0], [50.0, 0.0, 0.0]]),
    )
    assert omega[0, 0] == pytest.approx(-100.0 / (A * (1 - E2) + 1000.0), rel=1e-14)
    assert omega[0, 1] == 0.0 and omega[0, 2] == 0.0
    r_e = A / math.sqrt(1 - E2 * 0.75)
    assert omega[1, 1] == pytest.approx(50.0 / r_e, rel=1e-14)
    assert omega[1, 2] == pytest.approx(50.0 * math.sqrt(3) / r_e, rel=1e-13)


def test_row_loops_give_the_scalar_functions_numbers_bit_for_bit():
    """radii_of_m and gravity_rows_enu_mps2 (compiled loops, for Python callers with arrays)
    against the scalar functions called point by point, and radii_m's array signature."""
    rng = np.random.default_rng(5)
    lat = rng.uniform(-1.5, 1.5, 200)
    alt = rng.uniform(-400.0, 12000.0, 200)
    r_e, r_n = radii_of_m(lat)
    assert np.array_equal(r_e, [radii_m(x)[0] for x in lat])
    assert np.array_equal(r_n, [radii_m(x)[1] for x in lat])
    assert np.array_equal(r_n, radii_m(lat)[1])
    assert radii_of_m(lat[3]) == radii_m(lat[3])
    for model in (0, 1, 2):
        rows = gravity_rows_enu_mps2(model, lat, alt)
        assert np.array_equal(rows, [gravity_enu_mps2(model, x, h) for x, h in zip(lat, alt)])
