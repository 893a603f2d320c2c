"""The log agrees with the truth, checked without the navigator (docs/jsbsim.md).

Both checks integrate the log along the true trajectory with formulas written here (scipy's
rotations, midpoint rule), so a fault in the log or in the truth's frames shows up as a
drift of the integrated attitude or velocity from the truth:

* attitude: L_{k+1} = exp(hat(omega_k) dt) L_k exp(hat(Omega_x + u_x) dt)^T (eqs. 3.4, 3.5,
  3.12), the gyros minus the Earth rate and the transport rate of the true motion;
* velocity: dV/dt = L^T f + g + V x (Omega_x + 2 u_x) (eq. 3.14), with L at the middle
  of each interval and JSBSim's gravity.

c172p-circuit carries its IMU 0.58 m from the CG: its log holds the lever-arm terms and its
truth is the sensor point's (position, velocity and attitude in the geographic frame there),
so the same bounds hold; with the CG's truth the velocity would miss by 7.7e-7 m/s^2 from the
turn of the vertical over 0.5 m alone, and by the lever-arm velocity in every manoeuvre.
"""

import numpy as np
import pytest
from flights import flown
from scipy.spatial.transform import Rotation

from ins_sim.constants import JSBSIM_EARTH_RATE_RADPS
from ins_sim.files import imu_log, tables
from ins_sim.nav.attitude import attitude_matrix
from ins_sim.nav.earth import gravity_jsbsim_enu_mps2, radii_m

ARCSEC = np.radians(1.0 / 3600.0)
MM_PER_S = 1e-3
ATTITUDE_TOL_RAD = 0.01 * ARCSEC
"""Allows truth.csv's rounding of the angles (1e-8 deg, 4e-5 arcsec) and the midpoint rule
for the frame's turn; measured 5e-4 arcsec over the take-off and the turns."""
VELOCITY_TOL_MPS = 0.01 * MM_PER_S
"""Allows truth.csv's rounding of the velocity (1e-6 m/s) and the midpoint rule for the
Coriolis and gravity terms; measured 1.7e-3 mm/s. Resolving f at t_k instead of the middle
of the interval would leave millimetres per second after the rotation."""
FLIGHTS = [
    pytest.param(name, marks=pytest.mark.xdist_group(name))
    for name in ("takeoff", "turns", "c172p-circuit")
]


def _exp_hat(w_radps, dt_s):
    """exp(hat(w) dt) of eq. 3.12 for (n, 3) rates: hat(w) = -[w x], a rotation by -w dt."""
    return Rotation.from_rotvec(-w_radps * dt_s).as_matrix()


def _truth_arrays(name):
    _, run_dir = flown(name)
    truth = tables.read_csv(run_dir / "truth.csv")
    log = imu_log.read_log(run_dir / "imu.txt")
    lat = np.radians(truth["lat_deg"].to_numpy())
    alt = truth["alt_m"].to_numpy()
    v = truth[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy()
    L = attitude_matrix(
        *(np.radians(truth[c].to_numpy()) for c in ("psi_deg", "theta_deg", "gamma_deg"))
    )
    return log, lat, alt, v, L, np.diff(truth["t_s"].to_numpy())


def _frame_rates(lat, alt, v):
    """Transport rate Omega_x (eq. 3.6, radii 3.7) and Earth rate u_x in geographic axes."""
    r_east, r_north = radii_m(lat)
    omega = np.stack(
        [
            -v[:, 1] / (r_north + alt),
            v[:, 0] / (r_east + alt),
            v[:, 0] * np.tan(lat) / (r_east + alt),
        ],
        axis=-1,
    )
    u = JSBSIM_EARTH_RATE_RADPS * np.stack([np.zeros_like(lat), np.cos(lat), np.sin(lat)], axis=-1)
    return omega, u


def _mid(a):
    return 0.5 * (a[:-1] + a[1:])


def _angle_rad(A, B):
    return Rotation.from_matrix(A @ np.swapaxes(B, -1, -2)).magnitude()


@pytest.mark.slow
@pytest.mark.parametrize("name", FLIGHTS)
def test_attitude_from_gyros_tracks_truth(name):
    log, lat, alt, v, L_true, dt = _truth_arrays(name)
    omega, u = _frame_rates(lat, alt, v)
    body = _exp_hat(np.radians(log.omega_dps[:-1]), dt[:, None])
    frame = np.swapaxes(_exp_hat(_mid(omega + u), dt[:, None]), -1, -2)
    L = L_true[0].copy()
    L_int = np.empty_like(L_true)
    L_int[0] = L
    for k in range(len(dt)):
        L = body[k] @ L @ frame[k]
        L_int[k + 1] = L
    error = _angle_rad(L_int, L_true)
    assert error.max() < ATTITUDE_TOL_RAD


@pytest.mark.parametrize("name", FLIGHTS)
def test_specific_force_plus_gravity_matches_velocity_change(name):
    log, lat, alt, v, L_true, dt = _truth_arrays(name)
    omega, u = _frame_rates(lat, alt, v)
    rotations = Rotation.from_matrix(L_true)
    half = Rotation.from_rotvec(0.5 * (rotations[1:] * rotations[:-1].inv()).as_rotvec())
    L_mid = (half * rotations[:-1]).as_matrix()
    f_geo = (np.swapaxes(L_mid, -1, -2) @ log.f_mps2[:-1, :, None])[:, :, 0]
    g = np.stack(gravity_jsbsim_enu_mps2(_mid(lat), _mid(alt)), axis=-1)
    coriolis = np.cross(_mid(v), _mid(omega + 2.0 * u))
    dv = (f_geo + g + coriolis) * dt[:, None]
    v_int = v[0] + np.vstack([np.zeros(3), np.cumsum(dv, axis=0)])
    error = np.linalg.norm(v_int - v, axis=1)
    assert error.max() < VELOCITY_TOL_MPS
