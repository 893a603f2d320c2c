"""Study ``vertical``: the instability of the free vertical channel (manual 4.3, dynamic
equations 1) and its damping by outside altitude.

The manual's gravity (eq. 2.1) falls with height as g(h) = g(0) - 2 g_e h / a. A height error
dh makes the navigator subtract too little gravity, and the error feeds itself:

    dh'' = w_v^2 dh + b,  w_v^2 = 2 g_e / a,  tau = 1/w_v = sqrt(a / (2 g_e)) = 571 s

so a vertical accelerometer bias b entering at t = 0 gives dh(t) = (b / w_v^2)(cosh(w_v t) - 1)
(Titterton & Weston 2nd ed. section 3.5; Britting 1971). The baro2 and baro3 loops of
``ins_sim.nav.vertical`` bound it; their closed forms are there. An aircraft at rest is used, so
that nothing else moves the vertical channel; its altimeter reads the true height.
"""

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ins_sim.constants import BARO_LOOP_TIME_S, IMU_RATE_HZ, MG_MPS2
from ins_sim.files.imu_log import ImuLog
from ins_sim.flight.stationary import stationary
from ins_sim.nav.config import NavigatorConfig
from ins_sim.nav.navigator import alignment_samples, navigate
from ins_sim.nav.start import StartPoint
from ins_sim.nav.vertical import VERTICAL_RATE_RADPS, loop_error_m
from ins_sim.parameters import flag
from ins_sim.sensors.altimeter import altimeter_m
from ins_sim.studies.common import (
    ALIGN_S,
    DURATION_S,
    LAT_DEG,
    StudyResult,
    markdown_table,
    report_samples,
    thin,
)

BIASES_MG = (0.01, 0.1, 1.0)


def simulate_up_m(b_mps2, duration_s=DURATION_S, vertical="free"):
    """(t since alignment, height error) in s, m with a vertical bias b after the alignment;
    the baro modes read an altimeter that gives the true height."""
    log, truth = stationary(LAT_DEG, 0.0, 0.0, -30.0, 0.45, 0.0, ALIGN_S + duration_s)
    n0 = alignment_samples(ALIGN_S, IMU_RATE_HZ)
    f = log.f_mps2.copy()
    f[n0:] += b_mps2 * f[n0] / np.linalg.norm(f[n0])  # along the true vertical
    heights = None if vertical == "free" else altimeter_m(truth, log.t_s)
    nav = navigate(
        ImuLog(log.t_s, log.omega_dps, f),
        StartPoint(LAT_DEG, 0.0, 0.0),
        NavigatorConfig(align_s=ALIGN_S, vertical=vertical),
        altimeter_m=heights,
    ).frame
    return nav["t_s"].to_numpy() - ALIGN_S, nav["alt_m"].to_numpy()


def run(run_dir=None, duration_s=DURATION_S):
    """The free channel for three biases and the two loops for the largest, on a stationary
    hour (run_dir is not used)."""
    rows, curves = [], []
    cases = [("free", b) for b in BIASES_MG] + [("baro2", BIASES_MG[-1]), ("baro3", BIASES_MG[-1])]
    for mode, b_mg in cases:
        t, up = simulate_up_m(b_mg * MG_MPS2, duration_s, mode)
        theory = loop_error_m(mode, b_mg * MG_MPS2, t, BARO_LOOP_TIME_S)
        scale = np.abs(theory).max()
        curves.append((mode, b_mg, t, up, theory))
        for _, k in report_samples(t):
            rows.append(
                {
                    "vertical": mode,
                    "bias_mg": b_mg,
                    "t_min": float(t[k] / 60.0),
                    "up_sim_m": float(up[k]),
                    "up_theory_m": float(theory[k]),
                    "difference_of_peak": float(abs(up[k] - theory[k]) / scale),
                }
            )
    table = pd.DataFrame(rows)
    return StudyResult("vertical", table, _figure(curves), _markdown(table))


def _figure(curves):
    fig = Figure(figsize=(9, 5), layout="constrained")
    ax = fig.subplots()
    for k, (mode, b_mg, t, up, theory) in enumerate(curves):
        step = thin(len(t))
        ax.plot(t[step] / 60, np.abs(theory[step]), "-", lw=3, alpha=0.4, color=f"C{k}")
        ax.plot(
            t[step] / 60,
            np.abs(up[step]),
            "--",
            lw=1,
            color=f"C{k}",
            label=f"{mode}, bias {b_mg:g} mg",
        )
    ax.set_yscale("log")
    ax.set_ylim(1e-2, None)
    ax.set_xlabel("time since alignment (min)")
    ax.set_ylabel("|height error| (m)")
    ax.set_title("Vertical channel: navigator (dashed) against closed forms (thick)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return fig


def _markdown(table):
    tau_s = 1.0 / VERTICAL_RATE_RADPS
    worst = table["difference_of_peak"].max()
    end = table.groupby("vertical")["up_sim_m"].apply(lambda x: abs(x.iloc[-1]))
    peak3 = float(
        loop_error_m("baro3", BIASES_MG[-1] * MG_MPS2, 2.0 * BARO_LOOP_TIME_S)
    )  # at t = 2T
    return f"""# Study: the vertical channel

Rerun: `python -m ins_sim study vertical`

The manual's gravity (eq. 2.1) weakens with height, g(h) = g(0) - 2 g_e h / a. If the computed
height is too high by dh, the navigator removes too little gravity from the specific force and
the error accelerates itself: dh'' = w_v^2 dh + b with w_v^2 = 2 g_e / a. The channel is
unstable with time constant tau = sqrt(a / 2 g_e) = {tau_s:.0f} s; a vertical accelerometer
bias b gives dh = (b / w_v^2)(cosh(w_v t) - 1): b t^2 / 2 at first, e^(t/tau) later. A
mismatch of gravity models acts as such a bias: the manual's formula is 12-23 mGal weaker
than JSBSim's, 1.2-2.3e-4 m/s^2, which alone gives tens of metres after ten minutes and
kilometres after an hour.

Outside altitude tames it. The loops of `ins_sim/nav/vertical.py` feed the difference e between the
computed and the altimeter's height back into the channel: h' = V3 - k1 e, V3' = ... - k2 e - c,
and for baro3 c' = k3 e, an estimate of the accelerometer bias. With every root of the
characteristic polynomial at -1/T (T = {BARO_LOOP_TIME_S:g} s), a bias b gives
dh = b T^2 (1 - (1 + t/T) e^(-t/T)) with baro2 (a standing error b T^2) and dh = b t^2 e^(-t/T)/2
with baro3 (a peak of 2 b T^2/e^2 = {peak3:.1f} m for 1 mg at t = 2T, then back to zero).
Run them with `python -m ins_sim navigate RUN {flag("vertical")} baro3`.

An aircraft at rest at {LAT_DEG} deg, aligned on an ideal log; the bias enters along the true
vertical after the alignment; the altimeter reads the true height.

![vertical](vertical.png)

After {DURATION_S / 60:g} minutes with 1 mg: free {end["free"]:.3g} m, baro2 {end["baro2"]:.3g} m,
baro3 {end["baro3"]:.3g} m. Largest difference between simulation and closed form, as a
fraction of the case's peak error: {worst:.2%}.

{markdown_table(table)}
"""
