"""Attitude: the matrix L(psi, theta, gamma), its angles and the rotation exponential.

L maps geographic (East, North, Up) to instrument coordinates, l_z = L l_x (manual eq. 2.2).
Angles in radians: psi true heading counted toward West, theta pitch nose up, gamma roll
right wing down; the rotation sequence is psi about x3, theta about the new x1, gamma about
z2. The scalar functions are numba-compiled for the navigator's kernel, which inlines them
(``inline="always"``: no compilation of their own; docs/conventions.md, "Compiled kernels and
speed"); the plural ones apply them to (n,) angle arrays and (n, 3, 3) matrix stacks.
"""

import math

import numpy as np
from numba import njit

SERIES_ANGLE_RAD = 1e-3
"""Below this rotation angle the exponential uses its Taylor series (footnote 1 of 3.12):
the truncation error a^6/5040 is then under 1e-21, while 1 - cos(a) would lose digits."""


@njit(cache=True, inline="always")
def matrix_into(psi_rad, theta_rad, gamma_rad, out):
    """Write L(psi, theta, gamma) of eq. 2.2 into the (3, 3) array ``out``."""
    sp, cp = np.sin(psi_rad), np.cos(psi_rad)
    st, ct = np.sin(theta_rad), np.cos(theta_rad)
    sg, cg = np.sin(gamma_rad), np.cos(gamma_rad)
    out[0, 0] = cp * cg - sp * st * sg
    out[0, 1] = sp * cg + cp * st * sg
    out[0, 2] = -ct * sg
    out[1, 0] = -sp * ct
    out[1, 1] = cp * ct
    out[1, 2] = st
    out[2, 0] = cp * sg + sp * st * cg
    out[2, 1] = sp * sg - cp * st * cg
    out[2, 2] = ct * cg


@njit(cache=True, inline="always")
def angles_of(L):
    """(psi, theta, gamma) in rad of an attitude matrix (eq. 2.3 with atan2).

    gamma = atan2(-L13, L33), theta = atan2(L23, sqrt(L13^2 + L33^2)), psi = atan2(-L21, L22);
    psi and gamma in (-pi, pi], theta in [-pi/2, pi/2].
    """
    gamma = np.arctan2(-L[0, 2], L[2, 2])
    theta = np.arctan2(L[1, 2], np.sqrt(L[0, 2] ** 2 + L[2, 2] ** 2))
    psi = np.arctan2(-L[1, 0], L[1, 1])
    return psi, theta, gamma


@njit(cache=True, inline="always")
def rotation_exp_into(wx, wy, wz, dt_s, out):
    """Write exp(hat(w) dt) into ``out`` for a rate (wx, wy, wz) in rad/s held over dt_s (eq. 3.12).

    exp(hat(w)dt) = E + sin(|w|dt)/|w| hat(w) + (1 - cos(|w|dt))/|w|^2 hat(w)^2, with
    hat(w)^2 = w w^T - |w|^2 E; Taylor series of both coefficients when |w|dt is tiny.
    """
    px, py, pz = wx * dt_s, wy * dt_s, wz * dt_s
    a2 = px * px + py * py + pz * pz
    if a2 < SERIES_ANGLE_RAD * SERIES_ANGLE_RAD:
        s = 1.0 - a2 / 6.0 + a2 * a2 / 120.0
        k = 0.5 - a2 / 24.0 + a2 * a2 / 720.0
    else:
        a = np.sqrt(a2)
        s = np.sin(a) / a
        k = (1.0 - np.cos(a)) / a2
    out[0, 0] = 1.0 + k * (px * px - a2)
    out[1, 1] = 1.0 + k * (py * py - a2)
    out[2, 2] = 1.0 + k * (pz * pz - a2)
    out[0, 1] = s * pz + k * px * py
    out[1, 0] = -s * pz + k * px * py
    out[0, 2] = -s * py + k * px * pz
    out[2, 0] = s * py + k * px * pz
    out[1, 2] = s * px + k * py * pz
    out[2, 1] = -s * px + k * py * pz


@njit(cache=True, inline="always")
def matmul_into(a, b, out):
    """Write the product of the (3, 3) arrays a b into ``out`` (not a or b)."""
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j]


@njit(cache=True, inline="always")
def copy_into(a, out):
    """Write the (3, 3) array ``a`` into ``out``: element by element, which numba compiles in a
    fraction of the time of a slice assignment ``out[:, :] = a``."""
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, j]


def rotation_exp(omega_radps, dt_s):
    """exp(hat(omega) dt) as a new (3, 3) array (eq. 3.12)."""
    out = np.empty((3, 3))
    rotation_exp_into(
        float(omega_radps[0]), float(omega_radps[1]), float(omega_radps[2]), float(dt_s), out
    )
    return out


@njit(cache=True)
def _matrices(psi, theta, gamma, out):
    for i in range(psi.shape[0]):
        matrix_into(psi[i], theta[i], gamma[i], out[i])


@njit(cache=True)
def _angles(L, out):
    for i in range(L.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = angles_of(L[i])


def attitude_matrix(psi_rad, theta_rad, gamma_rad):
    """The attitude matrix L of eq. 2.2, geographic (East, North, Up) to instrument axes.

    Parameters
    ----------
    psi_rad, theta_rad, gamma_rad : float or (n,) array
        True heading counted toward West, pitch (nose up) and roll (right wing down), rad.

    Returns
    -------
    (3, 3) array for scalar angles, (n, 3, 3) for arrays: l_z = L l_x.
    """
    psi, theta, gamma = np.broadcast_arrays(
        *(np.asarray(a, dtype=float) for a in (psi_rad, theta_rad, gamma_rad))
    )
    out = np.empty(psi.shape + (3, 3))
    # contiguous angles whatever the caller's (a table's columns are strided): one signature
    flat = (np.ascontiguousarray(a.reshape(-1)) for a in (psi, theta, gamma))
    _matrices(*flat, out.reshape(-1, 3, 3))
    return out


def attitude_angles(L):
    """The manual's angles of attitude matrices (eq. 2.3, with atan2).

    Parameters
    ----------
    L : (3, 3) or (n, 3, 3) array
        Attitude matrices, geographic to instrument axes.

    Returns
    -------
    psi, theta, gamma : floats for one matrix, (n,) arrays for a stack; rad, psi and gamma in
        (-pi, pi], theta in [-pi/2, pi/2].
    """
    L = np.ascontiguousarray(L, dtype=float)
    out = np.empty(L.shape[:-2] + (3,))
    _angles(L.reshape(-1, 3, 3), out.reshape(-1, 3))
    if L.ndim == 2:
        return float(out[0]), float(out[1]), float(out[2])
    return out[..., 0], out[..., 1], out[..., 2]


def frame_matrices(frame):
    """The attitude matrices L (n, 3, 3), eq. 2.2, of the rows of a table with psi_deg,
    theta_deg, gamma_deg (tables.NAV_COLUMNS: truth.csv, nav.csv)."""
    return attitude_matrix(
        *(
            np.radians(frame[c].to_numpy(dtype=np.float64))
            for c in ("psi_deg", "theta_deg", "gamma_deg")
        )
    )


def wrap_rad(angle_rad):
    """Wrap one angle (a float, rad) to [-pi, pi): plain float arithmetic, for the per-sample
    loops (the pilot's heading, the packets' Euler rates)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def wrap_deg(angle_deg):
    """Wrap degrees to (-180, 180]."""
    wrapped = np.mod(np.asarray(angle_deg, dtype=float) + 180.0, 360.0) - 180.0
    return np.where(wrapped == -180.0, 180.0, wrapped)
