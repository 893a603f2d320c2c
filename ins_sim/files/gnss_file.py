"""GNSS fixes in a file (docs/formats.md, "GNSS fixes"), from the ``gnss`` command or any
other tool: CSV with a header; required ``t_s, lat_deg, lon_deg, alt_m`` (the fix's time tag,
s, on the log's clock; geodetic latitude and longitude, deg; height above the WGS-84
ellipsoid, m); optional ``v_east_mps, v_north_mps, v_up_mps`` (Earth-relative velocity in
geographic axes, m/s, all three or none) and per-row ``sigma_h_m, sigma_v_m, sigma_vel_mps``
(one-sigma errors of the row, m and m/s, positive), which override the navigator's settings.
Other columns are ignored. Rows in increasing time; every value finite and plausible."""

from ins_sim.exceptions import InputError
from ins_sim.files import tables

REQUIRED = ("t_s", "lat_deg", "lon_deg", "alt_m")
VELOCITY = ("v_east_mps", "v_north_mps", "v_up_mps")
SIGMAS = ("sigma_h_m", "sigma_v_m", "sigma_vel_mps")
MAX_SIGMA = 1e4
"""A per-row sigma above this (m, m/s) is no measurement."""


def read_gnss(path):
    """The fixes of a GNSS file as a DataFrame of REQUIRED and the optional columns it has;
    InputError naming the file and line of the first bad value, as every reader does."""
    header = tables.read_header(path)
    given = [c for c in VELOCITY if c in header]
    if given and len(given) != len(VELOCITY):
        missing = [c for c in VELOCITY if c not in header]
        raise InputError(path, f"velocity columns come as all three; missing {', '.join(missing)}")
    sigmas = [c for c in SIGMAS if c in header]
    frame = tables.read_csv(path, required=REQUIRED + tuple(given) + tuple(sigmas), extra=())
    for c in sigmas:
        values = frame[c].to_numpy(dtype=float)
        bad = ~((values > 0.0) & (values <= MAX_SIGMA))
        if bad.any():
            row = int(bad.nonzero()[0][0])
            raise InputError(
                tables.line_of_data_row(path, row),
                f"column {c} is {values[row]:g}; expected a sigma in (0, {MAX_SIGMA:g}]",
            )
    return frame
