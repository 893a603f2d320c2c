"""Study ``position``: position error from systematic accelerometer and gyro errors
(manual 4.3, dynamic equations 2), against the Schuler closed forms.

An aircraft at rest on the equator, level, heading North (z1 East, z2 North, z3 Up), aligned
on an ideal log; the error enters after the alignment. With the Schuler frequency
w_s = sqrt(g/(R_N + h)) (period 84.4 min; Titterton & Weston 2nd ed. section 12.3):

    North accelerometer bias b:      dN(t) = (b / w_s^2) (1 - cos w_s t)
    East-axis gyro bias eps (rad/s): dN(t) = -R eps (t - sin(w_s t) / w_s)

The second sign: a positive rate about East tilts the computed nose up by eps t, the computed
gravity leans South and drives the North velocity negative (the L^T f_z of eq. 3.14). On the
equator the North channel is free of Coriolis coupling (u sin phi = 0), so the closed forms
hold to first order; the Earth rate along North couples the tilt into azimuth at the level
(u t)^2/6, about one per cent after an hour.
"""

import math

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ins_sim.constants import DEG_RAD, EARTH_RATE_RADPS, HOUR_S, IMU_RATE_HZ, MG_MPS2, WGS84_A_M
from ins_sim.files.imu_log import ImuLog
from ins_sim.files.tables import match_times
from ins_sim.flight.stationary import stationary
from ins_sim.inputs import run as run_input
from ins_sim.nav.attitude import frame_matrices
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import gravity_manual_mps2, position_errors_m, radii_m
from ins_sim.nav.navigator import alignment_samples, navigate
from ins_sim.nav.start import StartPoint
from ins_sim.studies.common import (
    ALIGN_S,
    DURATION_S,
    StudyResult,
    flight_input,
    markdown_table,
    report_samples,
    thin,
)

CASES = (
    ("accel bias z2", "mg", 0.1),
    ("accel bias z2", "mg", 1.0),
    ("gyro bias z1", "deg/h", 0.01),
    ("gyro bias z1", "deg/h", 0.1),
)


def schuler_rate_radps(lat_rad=0.0, radius_m=None):
    """w_s = sqrt(g / R), g of eq. 2.1 at latitude lat_rad on the ellipsoid. R defaults to
    R_N (eq. 3.7), exact for the North channel; a flight couples both channels and takes
    the mean radius sqrt(R_E R_N)."""
    r_north = radii_m(lat_rad)[1]
    return math.sqrt(
        gravity_manual_mps2(lat_rad, 0.0) / (r_north if radius_m is None else radius_m)
    )


def theory_north_m(term, value, t_s):
    """North error (m) at rest on the equator of a North accelerometer bias or an East gyro
    bias (the closed forms of the module's docstring)."""
    w_s = schuler_rate_radps()
    if term == "accel bias z2":
        return value * MG_MPS2 / w_s**2 * (1.0 - np.cos(w_s * t_s))
    eps = value * DEG_RAD / HOUR_S
    return -radii_m(0.0)[1] * eps * (t_s - np.sin(w_s * t_s) / w_s)


def simulate_north_m(term, value, duration_s=DURATION_S):
    """(t since alignment, north error) in s, m from the navigator on the corrupted log."""
    log, _ = stationary(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ALIGN_S + duration_s)
    n0 = alignment_samples(ALIGN_S, IMU_RATE_HZ)
    omega, f = log.omega_dps.copy(), log.f_mps2.copy()
    if term == "accel bias z2":
        f[n0:, 1] += value * MG_MPS2
    else:
        omega[n0:, 0] += value / HOUR_S
    nav = navigate(
        ImuLog(log.t_s, omega, f), StartPoint(0.0, 0.0, 0.0), NavigatorConfig(align_s=ALIGN_S)
    ).frame
    north, _, _ = position_errors_m(
        0.0, 0.0, 0.0, nav["lat_deg"].to_numpy(), nav["lon_deg"].to_numpy(), nav["alt_m"].to_numpy()
    )
    return nav["t_s"].to_numpy() - ALIGN_S, north


FLIGHT_BIAS_MG = 1.0
"""Accelerometer bias of the flight cases, on the nose (z2) and right-wing (z1) axes."""


def forced_schuler_m(t_s, force_en_mps2, lat_rad):
    """Horizontal error (east, north) in m of the Schuler pendulum with Coriolis coupling,
    driven by the acceleration error force_en_mps2 (n, 2) in geographic East, North:

        rho'' + 2 i W rho' + w_s^2 rho = B(t),  rho = dE + i dN,  W = u sin(phi)

    (eq. 3.14 linearised: hat(2u) dV turns the velocity error at -2W). Its response to a
    unit impulse is G(t) = exp(-i W t) sin(w' t)/w' with w' = sqrt(w_s^2 + W^2), so
    rho(t) = integral of G(t - s) B(s) ds, evaluated by cumulative sums of exp(-i l s) B(s)
    for the two roots l = -W +- w' (trapezoid rule).
    """
    r_east, r_north = radii_m(lat_rad)
    w_s = schuler_rate_radps(lat_rad, math.sqrt(r_east * r_north))
    big_w = EARTH_RATE_RADPS * math.sin(lat_rad)
    w1 = math.sqrt(w_s**2 + big_w**2)
    b = force_en_mps2[:, 0] + 1j * force_en_mps2[:, 1]
    t = np.asarray(t_s, dtype=float)
    dt = np.diff(t)
    rho = np.zeros(len(t), dtype=complex)
    for root, sign in ((-big_w + w1, 1.0), (-big_w - w1, -1.0)):
        g = np.exp(-1j * root * t) * b
        integral = np.concatenate([[0.0], np.cumsum(0.5 * (g[1:] + g[:-1]) * dt)])
        rho += sign * np.exp(1j * root * t) * integral / (2j * w1)
    return rho.real, rho.imag


def flight_cases(run_dir, inp=None):
    """(rows, curves) of the accelerometer biases on a flight: the difference between the
    navigation of the biased and of the ideal log, against forced_schuler_m driven by the
    bias resolved in geographic axes with the true attitude. Both runs use the baro3 loop on
    the truth height, so that the unstable vertical channel stays out of the comparison.
    ``inp``: the run already resolved (studies.common.flight_input)."""
    inp = inp or flight_input(run_dir, "position")
    log, truth = run_input.read(inp)
    config = NavigatorConfig(gravity="jsbsim", vertical="baro3")
    heights = run_input.altimeter_heights(inp, log, truth, config)
    n0 = alignment_samples(inp.align_s, inp.rate_hz)

    def navigated(f_mps2):
        nav = run_input.navigate_run(
            inp, ImuLog(log.t_s, log.omega_dps, f_mps2), truth, config, altimeter_m=heights
        ).frame
        return np.column_stack(
            position_errors_m(
                nav["lat_deg"].iloc[0],
                nav["lon_deg"].iloc[0],
                0.0,
                nav["lat_deg"].to_numpy(),
                nav["lon_deg"].to_numpy(),
                0.0,
            )[:2]
        )

    ideal = navigated(log.f_mps2)
    t_rows, _ = match_times(truth, pd.DataFrame({"t_s": log.t_s[n0:]}))
    L_true = frame_matrices(t_rows)
    t = t_rows["t_s"].to_numpy() - t_rows["t_s"].iloc[0]
    lat = math.radians(inp.start.lat_deg)
    rows, curves = [], []
    for axis, term in ((1, "accel bias z2 (nose), flight"), (0, "accel bias z1 (wing), flight")):
        bias_z = np.zeros(3)
        bias_z[axis] = FLIGHT_BIAS_MG * MG_MPS2
        f = log.f_mps2.copy()
        f[n0:] += bias_z
        north_east = navigated(f) - ideal
        force_enu = np.einsum("nij,i->nj", L_true, bias_z)
        east_th, north_th = forced_schuler_m(t, force_enu[:, :2], lat)
        sim = np.hypot(north_east[:, 0], north_east[:, 1])
        scale = np.hypot(east_th, north_th).max()
        curves.append(
            (term, "mg", FLIGHT_BIAS_MG, t, north_east[:, 0], north_th, north_east[:, 1], east_th)
        )
        for _, k in report_samples(t):
            miss = math.hypot(north_east[k, 0] - north_th[k], north_east[k, 1] - east_th[k])
            rows.append(
                {
                    "term": term,
                    "value": FLIGHT_BIAS_MG,
                    "unit": "mg",
                    "t_min": float(t[k] / 60.0),
                    "north_sim_m": float(north_east[k, 0]),
                    "north_theory_m": float(north_th[k]),
                    "east_sim_m": float(north_east[k, 1]),
                    "east_theory_m": float(east_th[k]),
                    "difference_of_peak": float(miss / scale),
                    "horizontal_sim_m": float(sim[k]),
                }
            )
    return rows, curves


def run(run_dir=None, duration_s=DURATION_S):
    """The four cases on a stationary hour; with run_dir (a flight, e.g. runs/cruise-1h), the
    accelerometer biases on that flight too."""
    inp = None if run_dir is None else flight_input(run_dir, "position")
    rows, curves = [], []
    for term, unit, value in CASES:
        t, north = simulate_north_m(term, value, duration_s)
        theory = theory_north_m(term, value, t)
        scale = np.abs(theory).max()
        curves.append((term, unit, value, t, north, theory))
        for _, k in report_samples(t):
            rows.append(
                {
                    "term": term,
                    "value": value,
                    "unit": unit,
                    "t_min": float(t[k] / 60.0),
                    "north_sim_m": float(north[k]),
                    "north_theory_m": float(theory[k]),
                    "difference_of_peak": float(abs(north[k] - theory[k]) / scale),
                }
            )
    period_min = 2.0 * math.pi / schuler_rate_radps() / 60.0
    t, north = curves[1][3], curves[1][4]
    sim_period_min = (
        2.0 * t[np.argmax(north)] / 60.0 if t[-1] > 0.6 * period_min * 60 else float("nan")
    )
    flight_curves = []
    if run_dir is not None:
        more, flight_curves = flight_cases(run_dir, inp)
        rows += more
    table = pd.DataFrame(rows)
    return StudyResult(
        "position",
        table,
        _figure(curves, flight_curves),
        _markdown(table, period_min, sim_period_min, run_dir),
    )


def _figure(curves, flight_curves=()):
    fig = Figure(figsize=(11, 7 if not flight_curves else 10.5), layout="constrained")
    axes = fig.subplots(2 + (1 if flight_curves else 0), 2).ravel()
    for ax, (term, unit, value, t, north_sim, north_th, east_sim, east_th) in zip(
        axes[4:], flight_curves
    ):
        step = thin(len(t))
        ax.plot(
            t[step] / 60,
            north_th[step],
            "-",
            lw=3,
            alpha=0.4,
            color="C0",
            label="north, closed form",
        )
        ax.plot(t[step] / 60, north_sim[step], "-", lw=1, color="C1", label="north, navigator")
        ax.plot(
            t[step] / 60, east_th[step], "-", lw=3, alpha=0.4, color="C2", label="east, closed form"
        )
        ax.plot(t[step] / 60, east_sim[step], "-", lw=1, color="C3", label="east, navigator")
        ax.set_title(f"{term} = {value:g} {unit}", fontsize=10)
        ax.set_xlabel("time since alignment (min)")
        ax.set_ylabel("position error (m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax, (term, unit, value, t, north, theory) in zip(axes, curves):
        step = thin(len(t))
        ax.plot(t[step] / 60, theory[step], "-", lw=3, alpha=0.4, label="closed form")
        ax.plot(t[step] / 60, north[step], "-", lw=1, label="navigator")
        ax.set_title(f"{term} = {value:g} {unit}", fontsize=10)
        ax.set_xlabel("time since alignment (min)")
        ax.set_ylabel("North position error (m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    where = "at rest on the equator" + (" (top) and in flight (bottom)" if flight_curves else "")
    fig.suptitle(
        f"Position error of the manual's navigator {where} against the Schuler closed forms"
    )
    return fig


def _markdown(table, period_min, sim_period_min, run_dir=None):
    at_rest = table[~table["term"].str.endswith("flight")]
    worst = at_rest["difference_of_peak"].max()
    flight = table[table["term"].str.endswith("flight")]
    flight_text = (
        ""
        if run_dir is None
        else f"""
## In flight: `{run_dir}`

The same accelerometer bias ({FLIGHT_BIAS_MG:g} mg) on the nose and on the right-wing axis of the
flight's ideal log, after the alignment. In flight the instrument axes turn with the aircraft,
so the bias drives the pendulum along the track: B(t) = L(t)^T b, resolved with the true
attitude. At latitude phi the Coriolis term of eq. 3.14 couples North and East; with
rho = dE + i dN the linearised channel is rho'' + 2 i W rho' + w_s^2 rho = B(t), W = u sin(phi),
whose impulse response exp(-i W t) sin(w' t)/w', w' = sqrt(w_s^2 + W^2), turns the Schuler
oscillation's plane at -W (Foucault). The navigator's error is the difference between its runs
on the biased and the ideal log (so the Euler method's own error cancels), both with the baro3
loop on the true height so that the unstable vertical channel stays out. Largest difference
from the closed form, as a fraction of the peak error: {flight["difference_of_peak"].max():.2%}.
"""
    )
    return f"""# Study: position error from systematic sensor errors

Rerun: `python -m ins_sim study position` (at rest), or with a flight:
`python -m ins_sim fly scenarios/cruise-1h.yaml && python -m ins_sim study position runs/cruise-1h`

An aircraft at rest on the equator, level, heading North, aligned over {ALIGN_S:g} s on an
ideal log; one error enters the log after the alignment and the manual's navigator runs for
{DURATION_S / 60:g} minutes. The horizontal channel is a Schuler pendulum: a North velocity
error tilts the computed geographic frame by dV/R (eq. 3.6), and the tilt feeds back -g times
itself into the velocity (eq. 3.14). With w_s = sqrt(g/(R_N + h)):

- North accelerometer bias b: dV' = b - g a, a' = dV/R, so dN = (b/w_s^2)(1 - cos w_s t):
  an oscillation of period 2 pi / w_s = {period_min:.2f} min about b/w_s^2
  ({MG_MPS2 / schuler_rate_radps() ** 2 / 1000:.2f} km per mg, so a peak of twice that).
- gyro bias eps about East: the tilt a' = eps + dV/R, dV' = -g a, so
  dN = -R eps (t - sin(w_s t)/w_s): a drift at R eps, {WGS84_A_M * DEG_RAD / HOUR_S * 3.6:.0f} km/h
  (60 nautical miles an hour) per deg/h, with the Schuler ripple on top. The sign: a
  positive rate about East tilts the nose up, the computed gravity leans South.

Schuler period from the simulation (twice the time of the first peak of the 1 mg case):
{sim_period_min:.2f} min; closed form {period_min:.2f} min.

![position](position.png)

Largest difference between simulation and closed form, as a fraction of the peak error:
{worst:.2%}. On the equator the North channel has no Coriolis coupling; what remains is the
Earth rate along North turning the tilt into azimuth, of order (u t)^2/6 after t.
{flight_text}
{markdown_table(table)}
"""
