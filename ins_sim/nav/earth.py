"""The Earth model: WGS-84 radii of curvature, Earth rate, three normal-gravity models, and
distances on the ellipsoid (docs/algorithms.md, "The Earth model").

Latitudes are geodetic (rad), heights ellipsoidal (m); vectors are in geographic axes
(East, North, Up). The scalar functions are compiled by numba so that the navigator's kernel
calls them directly, inlined (``inline="always"``: no compilation of their own;
docs/conventions.md, "Compiled kernels and speed"); called from Python they take floats or
numpy arrays alike.
"""

import numpy as np
from numba import njit

from ins_sim import constants as c
from ins_sim.nav.attitude import wrap_deg
from ins_sim.nav.config import Gravity


@njit(cache=True, inline="always")
def radii_m(lat_rad):
    """Radii of curvature (R_E, R_N) in metres (manual eq. 3.7).

    R_E is the prime-vertical (East-West) radius, R_N the meridian radius.
    """
    w2 = 1.0 - c.WGS84_E2 * np.sin(lat_rad) ** 2
    r_east_m = c.WGS84_A_M / np.sqrt(w2)
    r_north_m = c.WGS84_A_M * (1.0 - c.WGS84_E2) / (w2 * np.sqrt(w2))
    return r_east_m, r_north_m


@njit(cache=True, inline="always")
def gravity_manual_mps2(lat_rad, alt_m):
    """Magnitude of normal gravity, m/s^2: Helmert's formula of the manual (eq. 2.1).

    g = g_e (1 + beta1 sin^2 phi - beta2 sin^2 2phi - 2h/a) - Delta g, along -x3.
    """
    return (
        c.HELMERT_GE_MPS2
        * (
            1.0
            + c.HELMERT_BETA1 * np.sin(lat_rad) ** 2
            - c.HELMERT_BETA2 * np.sin(2.0 * lat_rad) ** 2
            - 2.0 * alt_m / c.WGS84_A_M
        )
        - c.HELMERT_DG_MPS2
    )


@njit(cache=True, inline="always")
def gravity_somigliana_mps2(lat_rad, alt_m):
    """Magnitude of WGS-84 normal gravity, m/s^2, along -x3.

    Somigliana's closed formula on the ellipsoid (NIMA TR8350.2 eq. 4-1) with the
    second-order height correction (TR8350.2 eq. 4-3).
    """
    s2 = np.sin(lat_rad) ** 2
    gamma0 = c.SOMIGLIANA_GE_MPS2 * (1.0 + c.SOMIGLIANA_K * s2) / np.sqrt(1.0 - c.WGS84_E2 * s2)
    f = c.WGS84_F
    return gamma0 * (
        1.0
        - 2.0 / c.WGS84_A_M * (1.0 + f + c.SOMIGLIANA_M - 2.0 * f * s2) * alt_m
        + 3.0 * alt_m**2 / c.WGS84_A_M**2
    )


@njit(cache=True, inline="always")
def gravitation_jsbsim_mps2(r_x_m, r_y_m, r_z_m):
    """J2 gravitation of JSBSim's Earth (FGInertia; docs/algorithms.md), m/s^2, at the point r.

    G = -GM/r^2 [(1 + k(1 - 5s^2)) r_x/r, (1 + k(1 - 5s^2)) r_y/r, (1 + k(3 - 5s^2)) r_z/r],
    s = r_z/r, k = 1.5 J2 (a/r)^2. The field is symmetric about the polar axis, so r may be
    given in ECEF or in any frame that shares its z axis (JSBSim's ECI). Floats or arrays.
    """
    r = np.sqrt(r_x_m**2 + r_y_m**2 + r_z_m**2)
    s2 = (r_z_m / r) ** 2
    k = 1.5 * c.JSBSIM_J2 * (c.JSBSIM_A_M / r) ** 2
    gm_r3 = c.JSBSIM_GM_M3PS2 / r**3
    equatorial = -gm_r3 * (1.0 + k * (1.0 - 5.0 * s2))
    return equatorial * r_x_m, equatorial * r_y_m, -gm_r3 * (1.0 + k * (3.0 - 5.0 * s2)) * r_z_m


@njit(cache=True, inline="always")
def gravity_jsbsim_enu_mps2(lat_rad, alt_m):
    """Gravity vector of JSBSim's Earth in geographic axes, m/s^2: (east, north, up).

    J2 gravitation (gravitation_jsbsim_mps2) plus the centrifugal term Omega^2 (r_x, r_y, 0),
    at the ECEF point of geodetic latitude lat_rad, height alt_m on JSBSim's ellipsoid. Both
    terms are symmetric about the polar axis, so the result does not depend on longitude and
    the point is taken on the meridian lambda = 0. The East component is zero; the North one
    is the lean of the plumb line from the normal.
    """
    sin_lat = np.sin(lat_rad)
    cos_lat = np.cos(lat_rad)
    n_m = c.JSBSIM_A_M / np.sqrt(1.0 - c.JSBSIM_E2 * sin_lat**2)
    r_x = (n_m + alt_m) * cos_lat
    r_z = (n_m * (1.0 - c.JSBSIM_E2) + alt_m) * sin_lat
    g_x, _, g_z = gravitation_jsbsim_mps2(r_x, 0.0 * r_x, r_z)
    g_x = g_x + c.JSBSIM_EARTH_RATE_RADPS**2 * r_x
    g_north = -sin_lat * g_x + cos_lat * g_z
    g_up = cos_lat * g_x + sin_lat * g_z
    return 0.0 * g_up, g_north, g_up


@njit(cache=True, inline="always")
def gravity_enu_mps2(model, lat_rad, alt_m):
    """Gravity vector (east, north, up) in m/s^2 of the model ``model``, a member of
    nav.config.Gravity or its integer: MANUAL (eq. 2.1), SOMIGLIANA, JSBSIM (JSBSim's). The
    first two are normal to the ellipsoid by construction (g_x = (0, 0, -g)).
    """
    if model == Gravity.MANUAL:
        g = gravity_manual_mps2(lat_rad, alt_m)
        return 0.0 * g, 0.0 * g, -g
    if model == Gravity.SOMIGLIANA:
        g = gravity_somigliana_mps2(lat_rad, alt_m)
        return 0.0 * g, 0.0 * g, -g
    return gravity_jsbsim_enu_mps2(lat_rad, alt_m)


@njit(cache=True)
def _radii_rows(lat_rad, out):
    for i in range(lat_rad.shape[0]):
        out[0, i], out[1, i] = radii_m(lat_rad[i])


@njit(cache=True)
def _gravity_rows(model, lat_rad, alt_m, out):
    for i in range(lat_rad.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = gravity_enu_mps2(model, lat_rad[i], alt_m[i])


def radii_of_m(lat_rad):
    """radii_m (R_E, R_N) of a float or, element by element, of an array of latitudes (rad):
    a compiled loop over the scalar function, which numba compiles in a fraction of the time
    of radii_m's array signature, with the same numbers; a float goes through the same loop,
    so that the scalar function is not compiled on its own as well."""
    lat = np.asarray(lat_rad, dtype=np.float64)
    out = np.empty((2,) + lat.shape)
    _radii_rows(np.ascontiguousarray(lat).reshape(-1), out.reshape(2, -1))
    if lat.ndim == 0:
        return float(out[0]), float(out[1])
    return out[0], out[1]


def gravity_rows_enu_mps2(model, lat_rad, alt_m):
    """gravity_enu_mps2 of the model ``model`` at each of n points (latitudes in rad, heights
    in m, (n,) arrays): an (n, 3) array East, North, Up in m/s^2, by a compiled loop over
    the scalar function (see radii_of_m)."""
    lat = np.ascontiguousarray(lat_rad, dtype=np.float64)
    alt = np.ascontiguousarray(np.broadcast_to(alt_m, lat.shape), dtype=np.float64)
    out = np.empty((len(lat), 3))
    _gravity_rows(int(model), lat, alt, out)
    return out


def earth_rate_enu_radps(lat_rad, rate_radps=c.EARTH_RATE_RADPS):
    """Earth rate in geographic axes, u_x = (0, u cos phi, u sin phi), rad/s (section 3.2);
    ``rate_radps`` is u (the manual's by default, JSBSim's for its truth)."""
    lat_rad = np.asarray(lat_rad, dtype=float)
    u = rate_radps
    return np.stack([np.zeros_like(lat_rad), u * np.cos(lat_rad), u * np.sin(lat_rad)], axis=-1)


def transport_rate_enu_radps(lat_rad, alt_m, v_enu_mps):
    """Rate of the geographic frame relative to the Earth, Omega_x of eq. 3.6, rad/s, (n, 3):
    (-V2/(R_N + h), V1/(R_E + h), V1 tan(phi)/(R_E + h)) for the velocity v_enu_mps (n, 3).
    The navigator's kernel writes the same formula inline in its step."""
    v = np.asarray(v_enu_mps, dtype=float)
    r_east, r_north = radii_of_m(lat_rad)
    return np.stack(
        [
            -v[:, 1] / (r_north + alt_m),
            v[:, 0] / (r_east + alt_m),
            v[:, 0] * np.tan(lat_rad) / (r_east + alt_m),
        ],
        axis=-1,
    )


def position_errors_m(lat_true_deg, lon_true_deg, alt_true_m, lat_deg, lon_deg, alt_m):
    """Position error (north, east, up) in metres of (lat, lon, alt) from the truth.

    Parameters
    ----------
    lat_true_deg, lon_true_deg, alt_true_m : float or (n,) array
        True geodetic latitude and longitude (deg) and ellipsoidal height (m).
    lat_deg, lon_deg, alt_m : float or (n,) array
        The position to measure, same units.

    Returns
    -------
    north, east, up : float or (n,) array
        Metres along the true position's geographic axes. North is the meridian arc from the
        true latitude to the other at the true height, the integral of R_N(phi) + h (R_N of
        eq. 3.7) by Simpson's rule (error of order dphi^5: micrometres at 300 km); East is
        dlambda (R_E + h) cos phi, the arc along the true parallel, with dlambda wrapped to
        (-180, 180] deg; Up is dh.
    """
    lat_true = np.radians(lat_true_deg)
    d_lat = np.radians(np.asarray(lat_deg) - lat_true_deg)
    r_east, r_north_true = radii_of_m(lat_true)
    r_north_mid = radii_of_m(lat_true + 0.5 * d_lat)[1]
    r_north_end = radii_of_m(lat_true + d_lat)[1]
    d_lon_deg = wrap_deg(np.asarray(lon_deg) - lon_true_deg)
    north = d_lat * ((r_north_true + 4.0 * r_north_mid + r_north_end) / 6.0 + alt_true_m)
    east = np.radians(d_lon_deg) * (r_east + alt_true_m) * np.cos(lat_true)
    up = np.asarray(alt_m) - alt_true_m
    return north, east, up
