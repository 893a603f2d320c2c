"""Study ``attitude``: the Poisson equation of the attitude error and its check against the
real (nonlinear) error dynamics (manual 4.3, attitude 1 and 2).

Let L' = (E + hat(beta)) L be the computed attitude, beta the small rotation vector in
instrument axes. With L = A_z A_x^T, A_z' = hat(w_z) A_z and A_x' = hat(w_x) A_x (eqs. 3.4,
3.5; w_x = Omega_x + u_x), L' = hat(w_z) L - L hat(w_x). The computed quantities obey the same
law with w_z + nu (gyro error nu) and w_x + dw_x (dw_x from the errors of velocity and
position through eq. 3.6 and u_x(phi)). Subtracting and dropping second-order terms, with
hat(a) hat(b) - hat(b) hat(a) = -hat(a x b) (the manual's sign) and L hat(c) L^T = hat(L c):

    beta' = hat(w_z) beta + nu - L dw_x        (hat(w_z) beta = beta x w_z)

the Poisson equation of eq. 3.4 driven by the gyro error and the error of the geographic
frame's rate. At rest with dw_x neglected, beta grows as nu t for a constant bias.
"""

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ins_sim.constants import ARCSEC_RAD, DEG_RAD, HOUR_S, IMU_RATE_HZ
from ins_sim.files.imu_log import ImuLog
from ins_sim.flight.stationary import stationary
from ins_sim.inputs import run as run_input
from ins_sim.nav.attitude import frame_matrices, rotation_exp
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.earth import earth_rate_enu_radps, transport_rate_enu_radps
from ins_sim.nav.navigator import alignment_samples, navigate
from ins_sim.nav.start import StartPoint
from ins_sim.studies.common import ALIGN_S, LAT_DEG, StudyResult, markdown_table, sample_at, thin

MANOEUVRE_S = 600.0
BIAS_DPH = np.array([0.1, -0.2, 0.15])
"""Gyro bias nu in instrument axes, deg/h, entering after the alignment."""
REPORT_S = (10.0, 60.0, 120.0, 300.0, 600.0, 1800.0, 3600.0)


def manoeuvring_log(lat_deg=LAT_DEG, duration_s=MANOEUVRE_S):
    """An ideal log at rest with rolling, pitching and yawing rates of a few deg/s added after
    the alignment: only the rates matter for beta, whatever the trajectory they imply."""
    log, _ = stationary(lat_deg, 0.0, 150.0, -30.0, 0.45, 0.0, ALIGN_S + duration_s)
    n0 = alignment_samples(ALIGN_S, IMU_RATE_HZ)
    t = log.t_s[n0:] - log.t_s[n0]
    omega = log.omega_dps.copy()
    omega[n0:, 0] += 2.0 * np.sin(2 * np.pi * t / 37.0)
    omega[n0:, 1] += 5.0 * np.sin(2 * np.pi * t / 23.0)
    omega[n0:, 2] += 3.0 * np.sin(2 * np.pi * t / 61.0)
    return ImuLog(log.t_s, omega, log.f_mps2), StartPoint(lat_deg, 0.0, 150.0), ALIGN_S


def frame_rate_radps(frame):
    """w_x = Omega_x + u_x (eq. 3.6 and section 3.2) along a navigation result, (n, 3) rad/s."""
    lat = np.radians(frame["lat_deg"].to_numpy())
    v = frame[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy()
    return transport_rate_enu_radps(lat, frame["alt_m"].to_numpy(), v) + earth_rate_enu_radps(lat)


def beta_from(L_computed, L_reference):
    """beta of L' L^T = E + hat(beta), from the skew part (manual's hat): (n, 3) rad."""
    m = L_computed @ np.transpose(L_reference, (0, 2, 1))
    return 0.5 * np.column_stack(
        [m[:, 1, 2] - m[:, 2, 1], m[:, 2, 0] - m[:, 0, 2], m[:, 0, 1] - m[:, 1, 0]]
    )


def run(run_dir=None):
    """Bias the gyros of a log after its alignment; compare the navigator's beta with the
    Poisson equation integrated along the same run. run_dir: a flight (default: a synthetic
    manoeuvre)."""
    if run_dir is None:
        log, start, align_s = manoeuvring_log()
        source = "a synthetic manoeuvre at rest (rolling, pitching, yawing by a few deg/s)"
    else:
        inp = run_input.resolve(run_dir)
        log, start, align_s = run_input.read(inp)[0], inp.start, inp.align_s
        source = f"the flight {run_dir}"
    rate_hz = IMU_RATE_HZ if run_dir is None else inp.rate_hz
    n0 = alignment_samples(align_s, rate_hz)
    nu_radps = BIAS_DPH * DEG_RAD / HOUR_S
    omega_biased = log.omega_dps.copy()
    omega_biased[n0:] += np.degrees(nu_radps)
    config = NavigatorConfig(align_s=align_s)
    ideal = navigate(log, start, config, rate_hz=rate_hz).frame
    biased = navigate(
        ImuLog(log.t_s, omega_biased, log.f_mps2), start, config, rate_hz=rate_hz
    ).frame
    L, L_b = frame_matrices(ideal), frame_matrices(biased)
    beta_sim = beta_from(L_b, L)
    dw_x = frame_rate_radps(biased) - frame_rate_radps(ideal)
    omega = np.radians(log.omega_dps[n0:])
    dt = np.diff(ideal["t_s"].to_numpy())
    beta = np.zeros_like(beta_sim)
    beta_plain = np.zeros_like(beta_sim)
    for i in range(len(dt)):
        # beta' = hat(w_z) beta + nu - L dw_x: the exact flow of hat(w_z) over the step
        # (as eq. 3.12)
        rot = rotation_exp(omega[i], dt[i])
        beta[i + 1] = rot @ beta[i] + (nu_radps - L[i] @ dw_x[i]) * dt[i]
        beta_plain[i + 1] = rot @ beta_plain[i] + nu_radps * dt[i]
    t = ideal["t_s"].to_numpy() - ideal["t_s"].iloc[0]
    rows = []
    for t_report in REPORT_S:
        k = sample_at(t, t_report)
        if t_report > t[-1] + 0.01:
            continue
        size = np.linalg.norm(beta_sim[k])
        rows.append(
            {
                "t_s": float(t[k]),
                **{f"beta{j + 1}_sim_arcsec": float(beta_sim[k, j] / ARCSEC_RAD) for j in range(3)},
                **{f"beta{j + 1}_poisson_arcsec": float(beta[k, j] / ARCSEC_RAD) for j in range(3)},
                "poisson_relative_difference": float(np.linalg.norm(beta_sim[k] - beta[k]) / size),
                "without_dw_x_relative_difference": float(
                    np.linalg.norm(beta_sim[k] - beta_plain[k]) / size
                ),
            }
        )
    table = pd.DataFrame(rows)
    return StudyResult(
        "attitude", table, _figure(t, beta_sim, beta, beta_plain), _markdown(table, source)
    )


def _figure(t, beta_sim, beta, beta_plain):
    fig = Figure(figsize=(10, 6), layout="constrained")
    ax = fig.subplots()
    step = thin(len(t))
    for j in range(3):
        ax.plot(
            t[step],
            beta[step, j] / ARCSEC_RAD,
            "-",
            lw=3,
            alpha=0.4,
            color=f"C{j}",
            label=f"beta{j + 1} Poisson equation",
        )
        ax.plot(
            t[step],
            beta_sim[step, j] / ARCSEC_RAD,
            "--",
            lw=1,
            color=f"C{j}",
            label=f"beta{j + 1} navigator",
        )
        ax.plot(
            t[step],
            beta_plain[step, j] / ARCSEC_RAD,
            ":",
            lw=1,
            color=f"C{j}",
            label=f"beta{j + 1} without dw_x",
        )
    ax.set_xlabel("time since alignment (s)")
    ax.set_ylabel("attitude error beta, instrument axes (arcsec)")
    ax.set_title(
        f"Attitude error from a gyro bias of {BIAS_DPH.tolist()} deg/h: navigator against the "
        "Poisson equation"
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=3)
    return fig


def _markdown(table, source):
    worst = table["poisson_relative_difference"].max()
    return f"""# Study: the attitude error and its Poisson equation

Rerun: `python -m ins_sim study attitude [RUN]` (RUN: a flight's run directory)

Write the computed attitude as L' = (E + hat(beta)) L, with beta the small rotation vector in
instrument axes and the manual's hat (eq. 3.4). From L = A_z A_x^T and eqs. 3.4-3.5,
L' = hat(w_z) L - L hat(w_x), w_x = Omega_x + u_x. The computed matrices obey the same law with
the measured rate w_z + nu and the computed frame rate w_x + dw_x. Subtracting, keeping first
order terms, and using hat(a) hat(b) - hat(b) hat(a) = -hat(a x b) and L hat(c) L^T = hat(L c):

    beta' = hat(w_z) beta + nu - L dw_x

It is the Poisson equation (3.4) itself, driven by the gyro error nu and by the error dw_x of the
geographic frame's rate (velocity and latitude errors through eq. 3.6). A constant gyro bias
makes beta grow as nu t in the instrument axes while w_z turns it with the aircraft; over
minutes, dw_x closes the Schuler loop and bounds the level errors.

Check: {source}; a gyro bias nu = {BIAS_DPH.tolist()} deg/h enters after the alignment. beta
is taken from the navigator run on the biased log against the run on the ideal log (the real,
nonlinear dynamics), and the Poisson equation is integrated along the same run, with dw_x from
the two runs' velocities and positions.

![attitude](attitude.png)

Largest relative difference between the navigator's beta and the Poisson equation: {worst:.2%}.
Without the dw_x term the difference grows with time (last column): the frame-rate error
matters after a few minutes.

{markdown_table(table)}
"""
