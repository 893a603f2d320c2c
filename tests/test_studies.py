"""Each study's simulation against its closed form (manual section 4.3), within the stated
tolerances; and the ``study`` command's files."""

import math

import numpy as np
import pytest
from units import ARCMIN, MM

from ins_sim import cli
from ins_sim.constants import BARO_LOOP_TIME_S
from ins_sim.nav.attitude import attitude_matrix
from ins_sim.studies import alignment, attitude, position, vertical
from ins_sim.studies.common import LAT_DEG

# The manual's numbers (section 2, eq. 2.1), written here for the closed forms.
A_M = 6378137.0
"""WGS-84 semi-major axis."""
E2 = 6.6943799901413e-3
"""WGS-84 first eccentricity squared."""
U_RADPS = 2.0 * math.pi * (1.0 + 1.0 / 365.25) / 86400.0
"""The Earth rate: a turn and 1/365.25 of a turn per solar day."""
MG_MPS2 = 9.80665e-3
"""One milli-g, of the standard gravity."""
DT_S = 0.01
"""The studies' sample interval (100 Hz)."""


def gravity_mps2(lat_rad, alt_m=0.0):
    """Normal gravity of eq. 2.1: g_e (1 + beta1 sin^2 phi - beta2 sin^2 2phi - 2h/a) - Delta g."""
    s1, s2 = math.sin(lat_rad) ** 2, math.sin(2.0 * lat_rad) ** 2
    return 9.78030 * (1.0 + 5.302e-3 * s1 - 7e-6 * s2 - 2.0 * alt_m / A_M) - 14e-5


def alignment_errors_rad(term, value, lat_rad):
    """(psi, theta, gamma) of the manual's alignment (eqs. 3.1-3.3) linearised in one sensor
    error, for an aircraft level and heading North (z = x): the vertical is f/|f|, the North
    column (omega - L3 u sin phi)/(u cos phi); psi counts toward West. An accelerometer bias
    b1 leans the vertical toward the right wing: gamma = -b1/g and, through L3, psi =
    -b1 tan(phi)/g; b2 pitches it: theta = b2/g; an East gyro bias d1 leans North toward the
    right wing: psi = d1/(u cos phi); a misalignment acts as the bias it makes of the other
    axes' readings (m13 g, m23 g; m12 u cos phi + m13 u sin phi); vertical biases, North and
    Up gyro biases and scale factors leave every direction used in place."""
    g, tan = gravity_mps2(lat_rad), math.tan(lat_rad)
    kind, _, axis = term.rpartition(" ")
    if kind == "accel bias" and axis == "z1":
        b = value * MG_MPS2
        return -b * tan / g, 0.0, -b / g
    if kind == "accel bias" and axis == "z2":
        return 0.0, value * MG_MPS2 / g, 0.0
    if kind == "gyro bias" and axis == "z1":
        return math.radians(value) / 3600.0 / (U_RADPS * math.cos(lat_rad)), 0.0, 0.0
    m = value * 1e-3
    if term == "accel misalignment m13":
        return -m * tan, 0.0, -m
    if term == "accel misalignment m23":
        return 0.0, m, 0.0
    if term == "gyro misalignment m12":
        return m, 0.0, 0.0
    if term == "gyro misalignment m13":
        return m * tan, 0.0, 0.0
    assert kind in ("accel bias", "gyro bias", "accel scale", "gyro scale"), term
    return 0.0, 0.0, 0.0


def test_alignment_study_matches_first_order_theory():
    """Each simulated alignment error against the closed form written here: the closed forms
    are first order in the error's angle x (rad); what they leave out is of third order
    (sine, tangent, the orthonormalisation), at most x^3, 0.15 arcmin for the largest
    (0.3 deg/h East: 2 deg of heading) and 3e-4 arcmin for 3 mg; the terms without a first
    order leave the alignment within 1e-6 arcmin (rounding)."""
    table = alignment.run().table
    lat = math.radians(LAT_DEG)
    assert len(table) == 34 and set(table["term"]) == {t for t, _, _ in alignment.TERMS}
    for _, row in table.iterrows():
        expected = np.array(alignment_errors_rad(row["term"], row["value"], lat))
        simulated = np.array([row[f"{a}_sim_arcmin"] for a in ("psi", "theta", "gamma")])
        tolerance = np.abs(expected).max() ** 3 + 1e-6 * ARCMIN
        np.testing.assert_array_less(
            np.abs(simulated * ARCMIN - expected),
            tolerance,
            err_msg=f"{row['term']} {row['value']}",
        )
    assert (table["psi_sim_arcmin"].abs().max() * ARCMIN) == pytest.approx(
        math.radians(0.3 / 3600.0) / (U_RADPS * math.cos(lat)), rel=1e-3
    )  # the sweep reaches 2 deg of heading, where the third order shows


def schuler_rate_radps():
    """w_s = sqrt(g / R_N) on the equator: eq. 2.1's g and the meridian radius a (1 - e^2)."""
    return math.sqrt(gravity_mps2(0.0) / (A_M * (1.0 - E2)))


def north_error_m(term, value, t_s):
    """(North error m, its rate m/s) at rest on the equator of a North accelerometer bias b
    (mg) or an East gyro bias eps (deg/h) entering after the alignment (Titterton & Weston
    section 12.3): b/w_s^2 (1 - cos w_s t); -R eps (t - sin(w_s t)/w_s)."""
    w = schuler_rate_radps()
    if term == "accel bias z2":
        b = value * MG_MPS2
        return b / w**2 * (1.0 - np.cos(w * t_s)), b / w * np.sin(w * t_s)
    r_eps = A_M * (1.0 - E2) * math.radians(value) / 3600.0
    return -r_eps * (t_s - np.sin(w * t_s) / w), -r_eps * (1.0 - np.cos(w * t_s))


def test_position_study_follows_schuler():
    """The simulated North errors against the Schuler closed forms written here, within what
    they leave out: the Earth rate along North couples the tilt into azimuth at the relative
    level (u t)^2/6 (1 % after an hour), and the navigation samples lag by up to a sample
    interval (the rate times 10 ms), plus 1 mm. The period fitted to the simulated
    accelerometer-bias curves is 2 pi sqrt(R_N/g) = 84.3 min to 0.01 min."""
    result = position.run(duration_s=3600.0)
    table = result.table
    assert set(table["term"]) == {"accel bias z2", "gyro bias z1"} and len(table) == 28
    t = table["t_min"].to_numpy() * 60.0
    expected, rate = np.transpose(
        [north_error_m(r["term"], r["value"], r["t_min"] * 60.0) for _, r in table.iterrows()]
    )
    tolerance = np.abs(expected) * (U_RADPS * t) ** 2 / 6.0 + np.abs(rate) * DT_S + 1 * MM
    np.testing.assert_array_less(np.abs(table["north_sim_m"].to_numpy() - expected), tolerance)

    period_min = 2.0 * math.pi / schuler_rate_radps() / 60.0
    assert period_min == pytest.approx(84.4, rel=0.002)
    biased = table[table["term"] == "accel bias z2"]
    b, tb = biased["value"].to_numpy() * MG_MPS2, biased["t_min"].to_numpy() * 60.0
    periods_min = np.arange(80.0, 90.0, 0.001)
    w = 2.0 * math.pi / (periods_min[:, None] * 60.0)
    misfit = ((biased["north_sim_m"].to_numpy() - b / w**2 * (1.0 - np.cos(w * tb))) ** 2).sum(1)
    assert periods_min[np.argmin(misfit)] == pytest.approx(period_min, abs=0.01)
    assert "Schuler period from the simulation" in result.markdown


def vertical_error_m(mode, b_mps2, t_s, lat_rad):
    """(Height error m, its rate m/s) at t_s of a vertical bias b entering at t = 0, and the
    size the tolerance scales with: the error itself for the free channel, which only grows,
    the case's largest error for the loops, which pass through zero; the loops have every
    root at -1/T (T = BARO_LOOP_TIME_S, nav/vertical.py):

    * free: dh'' = w^2 dh + b, dh = b/w^2 (cosh(w t) - 1), with w^2 = 2 g_e/a (tau = 571 s)
      less (2 u cos phi)^2: the vertical velocity error drives an East one through the
      Coriolis term (dV_E = -2 u cos phi dh), which pulls back on the vertical;
    * baro2: b T^2 (1 - (1 + t/T) e^(-t/T)), settling at b T^2;
    * baro3: b t^2 e^(-t/T) / 2, largest at t = 2T: 2 b T^2 / e^2."""
    T, t = BARO_LOOP_TIME_S, np.asarray(t_s, dtype=float)
    if mode == "free":
        w = math.sqrt(2.0 * 9.78030 / A_M - (2.0 * U_RADPS * math.cos(lat_rad)) ** 2)
        dh = b_mps2 / w**2 * (np.cosh(w * t) - 1.0)
        return dh, b_mps2 / w * np.sinh(w * t), np.abs(dh)
    decay = np.exp(-t / T)
    if mode == "baro2":
        return b_mps2 * T**2 * (1.0 - (1.0 + t / T) * decay), b_mps2 * t * decay, b_mps2 * T**2
    return (
        b_mps2 * t**2 * decay / 2.0,
        b_mps2 * t * (1.0 - t / (2.0 * T)) * decay,
        2.0 * b_mps2 * T**2 / math.e**2,
    )


VERTICAL_TOLERANCE = {"free": 5e-4, "baro2": 5e-3, "baro3": 5e-3}
"""Tolerance of the closed forms, as a fraction of the size vertical_error_m gives: what they leave
out, the couplings of the vertical with the horizontal channels beyond the Coriolis term
(through the Schuler loop and the Earth rate), measured at 1.6e-4 (free, after 30 minutes:
5 m of 34 km), 1e-3 (baro2: 0.1 m of 98 m) and 1.2e-4 (baro3: 3 mm of 26 m)."""


def test_vertical_study_grows_as_cosh_and_the_loops_bound_it():
    """The simulated height errors against the closed forms written here (vertical_error_m),
    within VERTICAL_TOLERANCE of the error (free) or of the case's largest (loops) plus the
    rate over a sample interval; the free channel's time constant is sqrt(a / 2 g_e) = 571 s;
    after half an hour with 1 mg the free channel is 34 km off, baro2 holds b T^2 = 98 m,
    baro3 is back to 0."""
    assert math.sqrt(A_M / (2.0 * 9.78030)) == pytest.approx(571.0, abs=0.5)
    table = vertical.run(duration_s=1800.0).table
    assert len(table) == 20
    for (mode, b_mg), case in table.groupby(["vertical", "bias_mg"]):
        t = case["t_min"].to_numpy() * 60.0
        expected, rate, largest = vertical_error_m(mode, b_mg * MG_MPS2, t, math.radians(LAT_DEG))
        tolerance = VERTICAL_TOLERANCE[mode] * largest + np.abs(rate) * DT_S
        np.testing.assert_array_less(
            np.abs(case["up_sim_m"].to_numpy() - expected), tolerance, err_msg=f"{mode} {b_mg}"
        )
    last = table.groupby("vertical")["up_sim_m"].last().abs()
    assert last["free"] > 3e4 and last["baro2"] < 100.0 and last["baro3"] < 0.1


def test_attitude_study_poisson_equation():
    table = attitude.run().table
    assert table["poisson_relative_difference"].max() < 0.01
    # Leaving out the frame-rate error is wrong by more than 5 % after ten minutes.
    assert table["without_dw_x_relative_difference"].iloc[-1] > 0.05


def test_beta_from_a_known_small_rotation():
    L = attitude_matrix(np.array([0.3]), np.array([0.1]), np.array([-0.2]))
    beta = np.array([2e-6, -1e-6, 3e-6])
    hat = np.array([[0, beta[2], -beta[1]], [-beta[2], 0, beta[0]], [beta[1], -beta[0], 0]])
    np.testing.assert_allclose(attitude.beta_from((np.eye(3) + hat) @ L, L)[0], beta, rtol=1e-9)


def test_study_command_writes_table_figure_and_page(tmp_path, capsys):
    assert cli.main(["study", "alignment", "--out", str(tmp_path)]) == 0
    for name in ("alignment.csv", "alignment.png", "alignment.md"):
        assert (tmp_path / name).stat().st_size > 0
    assert "![alignment](alignment.png)" in (tmp_path / "alignment.md").read_text()
    assert "gyro bias z1" in capsys.readouterr().out


def test_latitude_study_against_closed_forms():
    from ins_sim.studies import latitude

    table = latitude.run(n_seeds=100).table
    biased = table[table["case"].str.contains("bias") & (table["dlat_theory_arcmin"].abs() > 1e-9)]
    rel = (biased["dlat_sim_arcmin"] - biased["dlat_theory_arcmin"]).abs() / biased[
        "dlat_theory_arcmin"
    ].abs()
    assert rel.max() < 0.01
    noisy = table[table["case"].str.contains("noise")]
    # 100 seeds: the spread's sampling error is 7 %; allow 3.5 sigma.
    ratio = noisy["dlat_sim_arcmin"] / noisy["dlat_theory_arcmin"]
    assert ratio.between(0.75, 1.25).all()
    nav = noisy[noisy["case"].str.startswith("navigation")]
    assert nav["per_seed_relative_difference"].max() < 0.01


@pytest.mark.xdist_group("cruise-1h")
def test_position_study_in_flight_follows_the_forced_schuler_pendulum():
    from flights import flown

    _, run_dir = flown("cruise-1h")  # cut short to 10 minutes of flight
    rows, _curves = position.flight_cases(run_dir)
    assert len(rows) >= 2 and max(r["difference_of_peak"] for r in rows) < 0.05
    assert min(r["horizontal_sim_m"] for r in rows if r["t_min"] >= 9.9) > 1000.0
