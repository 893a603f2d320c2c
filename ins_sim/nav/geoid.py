"""The geoid's height N above the WGS-84 ellipsoid (m), by EGM96, for files read by programs that
take heights above mean sea level (a KML viewer's ``absolute``, a GPX ``ele``): the height above
the geoid is H = h - N, h the ellipsoidal height the project uses everywhere else (the relation
of ellipsoidal, orthometric and geoid heights: Groves 2013, section 2.4.4).

The table, ``egm96-1deg.npy``, holds N in centimetres (int16) every STEP_DEG of latitude from
-90 deg and of longitude from -180 deg (181 x 360): every fourth point of the 15-minute grid
of NGA's EGM96 geoid (WW15MGH, a U.S. Government work, public domain) as PROJ distributes it,
``egm96_15.gtx`` (the Debian package proj-data 9.1.1), made by ``python -m ins_sim.nav.geoid
/usr/share/proj/egm96_15.gtx``. Interpolated bilinearly, it departs from the 15-minute grid by
0.42 m RMS over the globe (99 % of points within 1.7 m, 9.3 m at most over steep mountains
and trenches) and from NGA's published EGM96 test values by less than 0.5 m (tests/test_geoid.py).
Of the well-kept libraries, pyproj (PROJ) gives N only from this same grid file, which its
wheel does not carry, and GeographicLib's Python package has no geoid.
"""

import functools
import sys
from pathlib import Path

import numpy as np

TABLE_PATH = Path(__file__).with_name("egm96-1deg.npy")
STEP_DEG = 1.0
MODEL = "EGM96"
SHAPE = (181, 360)
"""Rows (latitude -90 to 90 deg) and columns (longitude -180 to 179 deg) of the table."""


@functools.cache
def table_m():
    """The table of N in metres, SHAPE."""
    return np.load(TABLE_PATH).astype(float) / 100.0


def undulation_m(lat_deg, lon_deg):
    """N (m) at geodetic latitudes and longitudes (deg, arrays of one shape), interpolated
    bilinearly in the table (longitude periodic)."""
    lat = np.clip(np.asarray(lat_deg, dtype=float), -90.0, 90.0)
    lon = np.asarray(lon_deg, dtype=float)
    grid = table_m()
    rows, cols = grid.shape
    y = (lat + 90.0) / STEP_DEG
    x = np.mod(lon + 180.0, 360.0) / STEP_DEG
    i = np.clip(np.floor(y).astype(int), 0, rows - 2)
    j = np.floor(x).astype(int) % cols
    fy, fx = y - i, x - np.floor(x)
    j1 = (j + 1) % cols
    return (
        grid[i, j] * (1 - fx) * (1 - fy)
        + grid[i, j1] * fx * (1 - fy)
        + grid[i + 1, j] * (1 - fx) * fy
        + grid[i + 1, j1] * fx * fy
    )


def table_from_gtx(path):
    """The table (N in cm, int16, SHAPE) of a 15-minute EGM96 grid in PROJ's GTX format: a
    header of four big-endian doubles (south-west latitude and longitude, steps, deg) and two
    int32 (rows, columns), then the rows from south to north of big-endian float32, m."""
    data = Path(path).read_bytes()
    lat0, lon0, dlat, dlon = np.frombuffer(data[:32], dtype=">f8")
    rows, cols = np.frombuffer(data[32:40], dtype=">i4")
    if (lat0, lon0, dlat, dlon, rows, cols) != (-90.0, -180.0, 0.25, 0.25, 721, 1440):
        raise ValueError(f"{path}: not the 15-minute EGM96 grid of PROJ")
    grid = np.frombuffer(data[40:], dtype=">f4").reshape(rows, cols)
    k = int(round(STEP_DEG / dlat))
    return np.rint(grid[::k, ::k].astype(float) * 100.0).astype("<i2")


if __name__ == "__main__":
    np.save(TABLE_PATH, table_from_gtx(sys.argv[1]))
