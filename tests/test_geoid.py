"""The EGM96 geoid table (nav.geoid) against NGA's published EGM96 test values (the geoid
heights of six points given with the EGM96 interpolation program, WW15MGH's INTPT.DAT and
OUTINTPT.DAT), and, where Debian's proj-data is installed, against the grid it was made from."""

from pathlib import Path

import numpy as np
import pytest

from ins_sim.nav import geoid

NGA_POINTS = [
    # latitude deg, longitude deg (0 to 360 East), N m: NGA's EGM96 test values
    (38.6281550, 269.7791550, -31.628),
    (-14.6212170, 305.0211140, -2.969),
    (46.8743190, 102.4487290, -43.575),
    (-23.6174460, 133.8747120, 15.871),
    (38.6254730, 359.9995000, 50.066),
    (-0.4667440, 0.0023000, 17.329),
]
GTX = Path("/usr/share/proj/egm96_15.gtx")


def test_the_table_gives_ngas_test_values_within_half_a_metre():
    lat, lon, n = (np.array(c) for c in zip(*NGA_POINTS))
    found = geoid.undulation_m(lat, lon)
    assert np.max(np.abs(found - n)) < 0.5
    # longitude East of 180 deg and its negative are the same place
    assert np.allclose(geoid.undulation_m(lat, lon - 360.0), found)


def test_near_moscow_the_geoid_is_about_15_m_above_the_ellipsoid():
    """The issue's figure: KML heights above the ellipsoid were about 15 m off near Moscow."""
    assert 14.0 < float(geoid.undulation_m(55.97, 37.41)) < 16.0


@pytest.mark.skipif(not GTX.is_file(), reason=f"no {GTX} (Debian's proj-data) here")
def test_the_shipped_table_is_made_from_projs_egm96_grid():
    made = geoid.table_from_gtx(GTX)
    assert made.dtype == np.int16 and made.shape == geoid.SHAPE
    assert np.array_equal(made, np.load(geoid.TABLE_PATH))
