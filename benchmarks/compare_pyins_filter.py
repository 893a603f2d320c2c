"""Comparison, not a benchmark of make bench: the aided navigator (nav.aided, docs/filter.md)
against pyins' feedback filter (nmayorov/pyins 1.0.1, ``pyins.filters.run_feedback_filter``)
on the same corrupted log, the same GNSS fixes and the same noise settings.

pyins is not a dependency: run this in a throwaway environment that has both,
    python -m venv /tmp/pv && /tmp/pv/bin/pip install . python-ins==1.0.1
    /tmp/pv/bin/python benchmarks/compare_pyins_filter.py runs/turns imu-tactical-matched.txt

RUN holds the log (IMU, default imu-tactical.txt), its truth.csv, gnss.csv (made by ``ins-sim
gnss RUN``) and run.json, which records the log's sensor errors and the fixes' noise. Both
filters start from the truth at the end of the alignment interval (ours: init truth; its
priors nav.aided.TRUTH_SIGMA, given to pyins as well) and take every fix's position and
velocity; both are told the same IMU model: random-constant biases with the turn-on sigmas,
white angle and velocity noise with the log's ARW and VRW (the filter's model of
nav.aided; a log made with scale factors, misalignments or Gauss-Markov biases is refused,
since pyins' model has no Gauss-Markov bias and ours no scale factor). Both are given
JSBSim's gravity as compare_pyins.py does (its kernel's down gravity replaced, the North
component added to its velocity increments through the true attitude), and pyins' covariance
step is ours, 1 s.

Frames, converted here only: instrument axes (right wing, nose, up) are pyins' body axes
(nose, right wing, down) as (z2, z1, -z3); its NED velocity is (v_north, v_east, -v_up); its
heading is the aviation heading, -psi; its position sigmas (north, east, down) and its roll,
pitch and heading sigmas (deg) are ours (sigma_north_m, sigma_east_m, sigma_up_m; gamma,
theta, psi in arcmin). Both are scored by scoring.nav_errors against truth.csv and by
scoring.inside_sigma on their own sigma grids.

Printed: the RMS over the navigation of the horizontal position error (m), of the
horizontal velocity error (m/s) and of the heading error (arcmin); the share of the sigma
grid's times at which north and east, v_east and v_north, psi lie inside 3 sigma (each
pair's mean); the filter's wall time, the median of REPEATS after one warm-up (ours:
nav.aided.navigate_aided on the read log; pyins: run_feedback_filter on its increments).
"""

import statistics
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from compare_pyins import _pyins

from ins_sim import api
from ins_sim.app import aided_result
from ins_sim.constants import DEG_RAD, HOUR_S, SQRT_HOUR_S
from ins_sim.files import tables
from ins_sim.inputs import run as run_input
from ins_sim.nav.aided import SIGMA_COLUMNS, TRUTH_SIGMA
from ins_sim.nav.earth import gravity_jsbsim_enu_mps2
from ins_sim.scoring import inside_sigma, nav_errors

REPEATS = 3
STEP_S = 1.0
"""pyins' covariance time step: nav.aided.DEFAULT_STEP_S, ours."""


def _matched_model(errors):
    """(gyro bias sigma rad/s, gyro noise rad/sqrt(s), accel bias sigma m/s^2, accel noise
    m/s/sqrt(s)), each (3,), of SensorErrors the two filters model alike."""
    a = np.asarray
    extra = {
        "gyro_scale_factor_ppm",
        "accel_scale_factor_ppm",
        "gyro_misalignment_rad",
        "accel_misalignment_rad",
        "gyro_bias_instability_dph",
        "accel_bias_instability_mps2",
        "gyro_rrw_dphrh",
        "accel_rrw_mps2rh",
    }
    present = sorted(key for key in extra if np.any(a(getattr(errors, key), float) != 0.0))
    if present:
        sys.exit(f"the log's sensor errors have {', '.join(present)}: not in both models")
    gyro_bias = np.hypot(a(errors.gyro_turn_on_bias_dph, float), a(errors.gyro_bias_dph, float))
    accel_bias = np.hypot(
        a(errors.accel_turn_on_bias_mps2, float), a(errors.accel_bias_mps2, float)
    )
    return (
        gyro_bias * DEG_RAD / HOUR_S,
        a(errors.gyro_arw_dprh, float) * DEG_RAD / SQRT_HOUR_S,
        accel_bias,
        a(errors.accel_vrw_mpsrh, float) / SQRT_HOUR_S,
    )


def _timed(run):
    """(the result of run(), median wall time of REPEATS calls after a warm-up, s)."""
    result = run()
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        run()
        times.append(time.perf_counter() - t0)
    return result, statistics.median(times)


def _figures(errors, sigma):
    """(RMS horizontal m, RMS horizontal velocity m/s, RMS heading arcmin, shares (3,))."""
    shares = inside_sigma.inside_shares(errors, sigma)

    def rms(*columns):
        return float(np.sqrt(np.mean(sum(errors[c].to_numpy() ** 2 for c in columns))))

    return (
        rms("north_m", "east_m"),
        rms("v_east_mps", "v_north_mps"),
        rms("psi_arcmin"),
        (
            0.5 * (shares["north_m"] + shares["east_m"]),
            0.5 * (shares["v_east_mps"] + shares["v_north_mps"]),
            shares["psi_arcmin"],
        ),
    )


def ours(run_dir, imu):
    """(figures, wall time s, the inputs pyins needs) of the aided navigator."""
    result = api.navigate(run_dir, imu=imu, gnss="gnss", init="truth", gravity="jsbsim")
    inp, aiding, config = result.input, result.aided.aiding, result.navigation.config
    log, truth = run_input.read(inp)
    (filtered, _), wall_s = _timed(
        lambda: aided_result.run_filter(inp, log, truth, config, aiding, False)
    )
    errors = nav_errors.errors(truth, filtered.navigation.frame)
    first_t_s = float(filtered.navigation.frame["t_s"].iloc[0])
    return _figures(errors, filtered.sigma), wall_s, (inp, aiding, log, truth, first_t_s)


def _increments(log, truth, first_t_s, strapdown, transform):
    """pyins' increments of the log from the sample at first_t_s on, with JSBSim's North
    gravity added (compare_pyins.py)."""
    n = int(np.flatnonzero(np.isclose(log.t_s, first_t_s, atol=1e-4))[0])
    dt_s = float(log.t_s[n + 1] - log.t_s[n])
    t = log.t_s[n:]
    omega = np.radians(log.omega_dps[n - 1 : -1]) * dt_s
    dv = log.f_mps2[n - 1 : -1] * dt_s
    imu = pd.DataFrame(
        {
            "gyro_x": omega[:, 1],
            "gyro_y": omega[:, 0],
            "gyro_z": -omega[:, 2],
            "accel_x": dv[:, 1],
            "accel_y": dv[:, 0],
            "accel_z": -dv[:, 2],
        },
        index=t,  # each sample at the end of its interval
    )
    increments = strapdown.compute_increments_from_imu(imu, "increment")
    rows = truth.set_index(tables.time_keys(truth["t_s"].to_numpy()))
    at = rows.loc[tables.time_keys(increments.index.to_numpy() - dt_s)]
    lat_rad = np.radians(at["lat_deg"].to_numpy())
    g_north = gravity_jsbsim_enu_mps2(lat_rad, at["alt_m"].to_numpy())[1]
    rph = np.column_stack(
        [at["gamma_deg"], at["theta_deg"], np.mod(-at["psi_deg"].to_numpy(), 360.0)]
    )
    c_nb = transform.mat_from_rph(rph)
    increments[["dv_x", "dv_y", "dv_z"]] += c_nb[:, 0, :] * (g_north * dt_s)[:, None]
    return increments


def pyins_filter(inputs, modules):
    """(figures, wall time s) of pyins' feedback filter on the same log, fixes and models."""
    strapdown, transform = modules
    from pyins import filters, inertial_sensor, measurements

    _, aiding, log, truth, first_t_s = inputs
    increments = _increments(log, truth, first_t_s, strapdown, transform)
    start = truth.loc[np.isclose(truth["t_s"], first_t_s, atol=1e-4)].iloc[0]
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
            "heading": np.mod(-start["psi_deg"], 360.0),
        },
        name=first_t_s,
    )
    fixes = aiding.fixes
    fixes = fixes[fixes["t_s"] > first_t_s + 1e-9]
    index = pd.Index(fixes["t_s"].to_numpy(dtype=float))
    positions = pd.DataFrame(
        {"lat": fixes["lat_deg"].values, "lon": fixes["lon_deg"].values},
        index=index,
    ).assign(alt=fixes["alt_m"].values)
    velocities = pd.DataFrame(
        {
            "VN": fixes["v_north_mps"].values,
            "VE": fixes["v_east_mps"].values,
            "VD": -fixes["v_up_mps"].values,
        },
        index=index,
    )
    sigma_h_m, sigma_v_m = aiding.sigma_m
    position = measurements.Position(positions, sigma_h_m)
    position.R = np.diag([sigma_h_m**2, sigma_h_m**2, sigma_v_m**2])  # north, east, down
    velocity = measurements.NedVelocity(velocities, aiding.vel_sigma_mps)
    gyro_bias, gyro_noise, accel_bias, accel_noise = _matched_model(aiding.errors)

    def body(x):  # instrument (z1, z2, z3) to pyins' body axes
        return np.array([x[1], x[0], x[2]])

    sp, sv, sa = TRUTH_SIGMA

    def run():
        return filters.run_feedback_filter(
            pva,
            sp,
            sv,
            np.degrees(sa),
            np.degrees(sa),
            increments,
            gyro_model=inertial_sensor.EstimationModel(body(gyro_bias), body(gyro_noise)),
            accel_model=inertial_sensor.EstimationModel(body(accel_bias), body(accel_noise)),
            measurements=[position, velocity],
            time_step=STEP_S,
        )

    result, wall_s = _timed(run)
    traj = result.trajectory
    frame = pd.DataFrame(
        {
            "t_s": traj.index.to_numpy(dtype=float),
            "lat_deg": traj["lat"].values,
            "lon_deg": traj["lon"].values,
            "alt_m": traj["alt"].values,
            "v_east_mps": traj["VE"].values,
            "v_north_mps": traj["VN"].values,
            "v_up_mps": -traj["VD"].values,
            "psi_deg": -traj["heading"].values,
            "theta_deg": traj["pitch"].values,
            "gamma_deg": traj["roll"].values,
        }
    )
    sd = result.trajectory_sd
    sigma = pd.DataFrame(
        dict(
            zip(
                SIGMA_COLUMNS,
                [
                    sd.index.to_numpy(dtype=float),
                    sd["north"].values,
                    sd["east"].values,
                    sd["down"].values,
                    sd["VE"].values,
                    sd["VN"].values,
                    sd["VD"].values,
                    60.0 * sd["heading"].values,
                    60.0 * sd["pitch"].values,
                    60.0 * sd["roll"].values,
                ],
            )
        )
    )
    return _figures(nav_errors.errors(truth, frame), sigma), wall_s


def main(run_dir, imu="imu-tactical.txt"):
    modules = _pyins()
    run_dir = Path(run_dir)
    ours_figures, ours_s, inputs = ours(run_dir, imu)
    pyins_figures, pyins_s = pyins_filter(inputs, modules)
    print(f"{run_dir.name}, {imu}, {len(inputs[1].fixes)} fixes, from t = {inputs[4]:g} s")
    print(
        "filter    RMS horiz m  RMS vel m/s  RMS psi arcmin  "
        "in 3 sigma: pos   vel    psi    time s (median of 3)"
    )
    for label, (pos, vel, psi, shares), wall_s in (
        ("ins_sim", ours_figures, ours_s),
        ("pyins", pyins_figures, pyins_s),
    ):
        cells = "".join(f"{100.0 * s:6.1f} %" for s in shares)
        print(f"{label:<9}{pos:11.3f}{vel:13.4f}{psi:16.3f}         {cells}{wall_s:9.2f}")


if __name__ == "__main__":
    main(*sys.argv[1:])
