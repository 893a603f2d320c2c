"""Comparison, not a benchmark of make bench: the manual and precise methods against pyins'
strapdown (nmayorov/pyins, ``pyins.strapdown.Integrator``), each started from the truth at
the first navigation sample of a flight's ideal log and given JSBSim's gravity.

pyins is not a dependency: run this in a throwaway environment that has both,
    python -m venv /tmp/pv && /tmp/pv/bin/pip install . python-ins==1.0.1
    /tmp/pv/bin/python benchmarks/compare_pyins.py runs/takeoff runs/turns runs/cruise-1h

pyins takes the log as increments (sensor_type "increment": the sample k, the mean over
[t_k, t_k+1], times dt) and adds its own coning and sculling terms from consecutive samples
(Savage 1998), as it would for an integrating IMU. Frames: the instrument axes z (right wing,
nose, up) are pyins' body axes (nose, right wing, down) as (z2, z1, -z3); its NED velocity
is (v_north, v_east, -v_up); its heading is the aviation heading, -psi. Its gravity is made
JSBSim's (nav.earth.gravity_jsbsim_enu_mps2): the down component replaces pyins' normal
gravity in its kernel, and the North component, which its kernel does not hold, is added to
each velocity increment through the true attitude (an error of the attitude error times
5e-5 m/s^2, far below what is measured). Printed: the horizontal error at the end (m) and
the integration's wall time (s, median of REPEATS, numba compiled before timing).
"""

import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np
import pandas as pd

from ins_sim import api
from ins_sim.files import imu_log, runs, tables
from ins_sim.nav.earth import gravity_jsbsim_enu_mps2, position_errors_m

REPEATS = 3


@numba.njit
def _jsbsim_gravity_down(lat_deg, alt_m):
    return -gravity_jsbsim_enu_mps2(np.radians(lat_deg), alt_m)[2]


def _pyins():
    """pyins with JSBSim's gravity in its integration kernel (set before it compiles)."""
    import pyins._numba_integrate as kernel

    kernel.gravity = _jsbsim_gravity_down
    from pyins import strapdown, transform

    return strapdown, transform


def _pyins_end_m(run_dir, strapdown, transform):
    """(horizontal error at the end, m; integration time, s) of pyins from the truth."""
    settings = tables.read_json(run_dir / runs.SETTINGS_NAME)
    log = imu_log.read_log(run_dir / "imu.txt", settings["imu"]["rate_hz"])
    truth = tables.read_csv(run_dir / runs.TRUTH_NAME)
    dt_s = 1.0 / settings["imu"]["rate_hz"]
    n = int(round((settings["settle_s"] + settings["align_s"] - log.t_s[0]) / dt_s))
    t0 = truth.index[np.isclose(truth["t_s"], log.t_s[n], atol=1e-4)][0]
    truth = truth.loc[t0:].reset_index(drop=True)  # truth row i at log sample n + i
    # samples n - 1 (pyins' "before" sample) to the last whose interval ends on a truth row
    last = n + len(truth) - 1
    omega = np.radians(log.omega_dps[n - 1 : last]) * dt_s
    dv = log.f_mps2[n - 1 : last] * dt_s
    imu = pd.DataFrame(
        {
            "gyro_x": omega[:, 1],
            "gyro_y": omega[:, 0],
            "gyro_z": -omega[:, 2],
            "accel_x": dv[:, 1],
            "accel_y": dv[:, 0],
            "accel_z": -dv[:, 2],
        },
        index=log.t_s[n : last + 1],  # each sample at the end of its interval
    )
    increments = strapdown.compute_increments_from_imu(imu, "increment")
    rph = truth[["gamma_deg", "theta_deg"]].to_numpy()
    heading = np.mod(-truth["psi_deg"].to_numpy(), 360.0)
    # JSBSim's North gravity, which pyins' kernel leaves out, into body axes at mid-interval
    lat_rad = np.radians(truth["lat_deg"].to_numpy())
    g_north = gravity_jsbsim_enu_mps2(lat_rad, truth["alt_m"].to_numpy())[1]
    mid = 0.5 * (g_north[:-1] + g_north[1:])
    c_nb = transform.mat_from_rph(np.column_stack([rph, heading])[:-1])
    increments[["dv_x", "dv_y", "dv_z"]] += c_nb[:, 0, :] * (mid * dt_s)[:, None]
    start = truth.iloc[0]
    pva = pd.Series(
        {
            "lat": start["lat_deg"],
            "lon": start["lon_deg"],
            "alt": start["alt_m"],
            "VN": start["v_north_mps"],
            "VE": start["v_east_mps"],
            "VD": -start["v_up_mps"],
            "roll": start["gamma_deg"],
            "pitch": start["theta_deg"],
            "heading": heading[0],
        }
    )
    times = []
    for _ in range(REPEATS + 1):  # the first compiles
        wall0 = time.perf_counter()
        trajectory = strapdown.Integrator(pva).integrate(increments)
        times.append(time.perf_counter() - wall0)
    end, true_end = trajectory.iloc[-1], truth.iloc[-1]
    north, east, _ = position_errors_m(
        true_end["lat_deg"], true_end["lon_deg"], true_end["alt_m"], end.lat, end.lon, end.alt
    )
    return float(np.hypot(north, east)), statistics.median(times[1:])


def _ours_end_m(run_dir, method):
    """(horizontal error at the end, m; navigation time, s) of a method from the truth."""
    times = []
    for _ in range(REPEATS + 1):
        wall0 = time.perf_counter()
        result = api.navigate(run_dir, method=method, gravity="jsbsim", init="truth")
        times.append(time.perf_counter() - wall0)
    return float(result.scored.errors["horizontal_m"].iloc[-1]), statistics.median(times[1:])


def main(run_dirs):
    strapdown, transform = _pyins()
    print("flight        manual m (s)      precise m (s)     pyins m (s)")
    for run_dir in map(Path, run_dirs):
        figures = [_ours_end_m(run_dir, m) for m in ("manual", "precise")]
        figures.append(_pyins_end_m(run_dir, strapdown, transform))
        cells = "".join(f"{m:10.4g} ({s:5.3f})" for m, s in figures)
        print(f"{run_dir.name:<12}{cells}")


if __name__ == "__main__":
    main(sys.argv[1:])
