"""Every scenario in scenarios/ flies, and its run directory passes physical checks.

Checks read the files the run wrote (imu.txt, truth.csv, run.json) and compare them with
physics and with the manual's limits, in physical units: the aircraft is still during the
alignment and its log reads JSBSim's gravity and Earth rate; it lifts off at the manual's
speeds; pitch and bank stay within the manual's ranges; each phase reaches its target.
"""

import numpy as np
import pytest
from flights import flown, scenario_names

from ins_sim.constants import JSBSIM_EARTH_RATE_RADPS
from ins_sim.files import imu_log, tables
from ins_sim.flight.jsbsim_fdm import columns
from ins_sim.flight.phases import Climb, Heading, Level, Takeoff, Turn
from ins_sim.flight.pilot import FLAPS_RETRACT_S
from ins_sim.flight.scenario import (
    ALT_TOLERANCE_M,
    BANK_RANGE_DEG,
    CLIMB_PITCH_RANGE_DEG,
    HEADING_TOLERANCE_DEG,
)
from ins_sim.nav.earth import gravity_jsbsim_enu_mps2, position_errors_m

CM = 0.01
DEG_PER_H_RADPS = np.radians(1.0) / 3600.0
STILL_M = 1 * CM
GRAVITY_TOL_MPS2 = 1e-4
EARTH_RATE_TOL_RADPS = 0.01 * DEG_PER_H_RADPS
PITCH_MARGIN_DEG = 0.5
"""Overshoot of the pitch loop allowed past the manual's 2-8 deg (the commanded pitch stays
inside)."""
PITCH_NEVER_DEG = 15.0
LIFTOFF_MPS = {"737": (70.0, 90.0), "c172p": (25.0, 35.0)}
"""Lift-off speeds: the manual's for the airliner (section 4.1); for the Cessna 172P, its
rotation at 55 kt (28 m/s) and lift-off a few knots above."""
TURN_STEADY_AFTER_S = 15.0
"""Roll-in time excluded from the bank check of a turn."""
TURN_STEADY_REMAINING_DEG = 15.0
"""Heading still to turn below which the roll-out has begun."""

SCENARIOS = [pytest.param(name, marks=pytest.mark.xdist_group(name)) for name in scenario_names()]


def _run(name):
    result, run_dir = flown(name)
    truth = tables.read_csv(
        run_dir / "truth.csv",
        required=tables.NAV_COLUMNS + ("wow", "h_agl_m", "heading_deg", "vc_mps"),
    )
    log = imu_log.read_log(run_dir / "imu.txt")
    settings = tables.read_json(run_dir / "run.json")
    return result, truth, log, settings


def _phase_rows(truth, name):
    rows = truth[truth["phase"] == name]
    assert len(rows), f"phase {name!r} never flown"
    return rows


def _completed_phases(result, truth):
    """Phases followed by another, or the last one of a flight not cut short."""
    names = [p.name for p in result.scenario.phases]
    started = list(dict.fromkeys(truth["phase"]))
    done = [n for n in names if n in started[:-1]]
    if result.duration_s is None:
        done.append(started[-1])
    return [p for p in result.scenario.phases if p.name in done]


@pytest.mark.slow
@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_flies_and_writes_its_run(name):
    result, truth, log, settings = _run(name)
    assert len(log) == len(truth)
    assert np.array_equal(np.rint(log.t_s * 1e4), np.rint(truth["t_s"].to_numpy() * 1e4))
    assert log.t_s[0] == pytest.approx(result.scenario.settle_s)
    assert settings["imu"] == {
        "rate_hz": 100.0,
        "lever_arm_m": list(result.scenario.imu.lever_arm_m),
        "increments": "exact",
    }
    assert settings["align_s"] >= 180.0
    assert [p["name"] for p in settings["phases"]] == list(dict.fromkeys(truth["phase"]))[1:]
    if result.duration_s is None:
        assert [p["name"] for p in settings["phases"]] == [p.name for p in result.scenario.phases]
    else:
        assert truth["t_s"].iloc[-1] - truth["t_s"].iloc[0] == pytest.approx(
            settings["align_s"] + result.duration_s, abs=0.011
        )


@pytest.mark.parametrize("name", SCENARIOS)
def test_alignment_is_still_and_reads_gravity_and_earth_rate(name):
    _result, truth, log, settings = _run(name)
    n = int(round(settings["align_s"] * 100))
    a = truth.iloc[:n]
    assert (a["phase"] == "alignment").all()
    north, east, up = position_errors_m(
        a["lat_deg"].iloc[0],
        a["lon_deg"].iloc[0],
        a["alt_m"].iloc[0],
        a["lat_deg"],
        a["lon_deg"],
        a["alt_m"],
    )
    assert np.sqrt(north**2 + east**2 + up**2).max() < STILL_M
    g = np.linalg.norm(
        np.stack(
            gravity_jsbsim_enu_mps2(np.radians(a["lat_deg"].to_numpy()), a["alt_m"].to_numpy()),
            axis=-1,
        ),
        axis=-1,
    )
    assert np.abs(np.linalg.norm(log.f_mps2[:n], axis=1) - g).max() < GRAVITY_TOL_MPS2
    rate = np.linalg.norm(np.radians(log.omega_dps[:n]), axis=1)
    assert np.abs(rate - JSBSIM_EARTH_RATE_RADPS).max() < EARTH_RATE_TOL_RADPS


@pytest.mark.parametrize("name", SCENARIOS)
def test_alignment_log_matches_jsbsims_accelerometer_truth(name):
    """At rest the log's specific force equals JSBSim's own forces / mass at the CG
    (docs/jsbsim.md), a quantity the log is not made from."""
    result, _, log, settings = _run(name)
    n = int(round(settings["align_s"] * 100))
    f_forces = columns(result.states, "force_z1_n", "force_z2_n", "force_z3_n") / columns(
        result.states, "mass_kg"
    )
    assert np.abs(log.f_mps2[:n] - f_forces[:n]).max() < GRAVITY_TOL_MPS2


@pytest.mark.parametrize("name", SCENARIOS)
def test_lifts_off_at_the_manuals_speed(name):
    result, truth, _, _ = _run(name)
    off = np.flatnonzero(truth["wow"].to_numpy() == 0)
    assert len(off), "never left the ground"
    assert (truth["wow"].to_numpy()[off[0] :] == 0).all(), "touched the ground again"
    low, high = LIFTOFF_MPS[result.scenario.aircraft.name]
    assert low <= truth["vc_mps"].iloc[off[0]] <= high
    assert low <= result.liftoff_speed_mps <= high


@pytest.mark.parametrize("name", SCENARIOS)
def test_pitch_within_the_manuals_limits(name):
    result, truth, _, _ = _run(name)
    low, high = CLIMB_PITCH_RANGE_DEG
    for phase in result.scenario.phases:
        if isinstance(phase, Climb) and phase.name in set(truth["phase"]):
            pitch = _phase_rows(truth, phase.name)["theta_deg"]
            assert (
                low - PITCH_MARGIN_DEG <= pitch.min() and pitch.max() <= high + PITCH_MARGIN_DEG
            ), phase.name
    airborne = truth[truth["wow"] == 0]
    takeoff = airborne[airborne["phase"] == result.scenario.phases[0].name]
    assert takeoff["theta_deg"].max() <= high + PITCH_MARGIN_DEG
    assert truth["theta_deg"].abs().max() < PITCH_NEVER_DEG


CLIMB_SETTLE_S = 10.0
"""First seconds of a climb, while the pitch loop takes over from the take-off's."""
CLIMB_RATE_REL = 0.35
"""The median vertical speed of a climb against its target: min(climb_mps, the rate the
aircraft file's level_throttle and climb_mps_per_throttle give at the phase's thrust)."""
NEAR_GROUND_M = 1000.0
"""Height above the runway up to which the aircraft file's climb rate holds (its thrust falls
with the air's density higher up)."""


@pytest.mark.parametrize("name", SCENARIOS)
def test_no_climb_loses_height_and_each_climbs_near_its_rate(name):
    """After CLIMB_SETTLE_S every climb phase climbs (JSBSim's vertical speed positive, the
    height never below the highest reached), and below the height where the pilot eases off
    (climb_mps over vertical_speed_per_m under alt_m), below NEAR_GROUND_M above the runway,
    with the take-off flaps retracted (FLAPS_RETRACT_S after flaps_up_agl_m), its median
    vertical speed is the phase's target, the lesser of climb_mps and what its thrust
    sustains, to CLIMB_RATE_REL."""
    result, truth, _, _ = _run(name)
    aircraft = result.scenario.aircraft
    climbs = [p for p in result.scenario.phases if isinstance(p, Climb)]
    assert climbs
    for phase in climbs:
        rows = _phase_rows(truth, phase.name)
        rows = rows[rows["t_s"] - rows["t_s"].iloc[0] > CLIMB_SETTLE_S]
        alt = rows["alt_m"].to_numpy()
        assert rows["v_up_mps"].min() > 0.0, phase.name
        assert np.all(alt >= np.maximum.accumulate(alt)), phase.name
        agl = rows["h_agl_m"].to_numpy()
        flaps_up = agl > aircraft.flaps_up_agl_m
        t_s = rows["t_s"].to_numpy()
        clean = (
            t_s >= t_s[flaps_up][0] + FLAPS_RETRACT_S
            if flaps_up.any() and aircraft.takeoff_flaps > 0.0
            else np.ones(len(rows), bool)
        )
        below = (
            clean
            & (alt < phase.alt_m - phase.climb_mps / aircraft.gains.vertical_speed_per_m)
            & (agl < NEAR_GROUND_M)
        )
        assert below.sum() > 1000, phase.name  # 10 s or more of the steady climb
        target = min(phase.climb_mps, aircraft.climb_rate_mps(phase.throttle))
        assert np.median(rows["v_up_mps"][below]) == pytest.approx(target, rel=CLIMB_RATE_REL), (
            phase.name
        )


def _turned_deg(rows):
    """Heading change from the phase's first row, unwrapped (positive to the right), deg."""
    return (
        np.degrees(np.unwrap(np.radians(rows["heading_deg"].to_numpy())))
        - rows["heading_deg"].iloc[0]
    )


@pytest.mark.parametrize("name", SCENARIOS)
def test_bank_within_the_manuals_limits_in_turns(name):
    result, truth, _, _ = _run(name)
    low, high = BANK_RANGE_DEG
    assert truth["gamma_deg"].abs().max() <= high
    for phase in result.scenario.phases:
        if not isinstance(phase, Turn | Heading) or phase.name not in set(truth["phase"]):
            continue
        rows = _phase_rows(truth, phase.name)
        turned = _turned_deg(rows)
        if isinstance(phase, Turn):
            remaining = phase.turn_deg - turned
        else:
            remaining = (phase.heading_deg - rows["heading_deg"].to_numpy() + 180.0) % 360.0 - 180.0
        steady = (np.abs(remaining) > TURN_STEADY_REMAINING_DEG) & (
            rows["t_s"] - rows["t_s"].iloc[0] > TURN_STEADY_AFTER_S
        )
        bank = rows["gamma_deg"][steady].abs()
        assert len(bank) > 100, phase.name
        assert low <= bank.min() and bank.max() <= high, phase.name


@pytest.mark.parametrize("name", SCENARIOS)
def test_each_phase_reaches_its_target(name):
    result, truth, _, _ = _run(name)
    hold_m = None
    for phase in result.scenario.phases:
        if phase.name not in set(truth["phase"]):
            continue
        rows = _phase_rows(truth, phase.name)
        completed = phase in _completed_phases(result, truth)
        end = truth.iloc[min(rows.index[-1] + 1, len(truth) - 1)]  # the state that ended the phase
        if isinstance(phase, Takeoff) and completed:
            assert end["h_agl_m"] >= phase.until_agl_m - 1.0
        if isinstance(phase, Climb):
            hold_m = phase.alt_m
            if completed:
                assert abs(end["alt_m"] - phase.alt_m) <= ALT_TOLERANCE_M
        if isinstance(phase, Level):
            hold_m = (
                phase.alt_m
                if phase.alt_m is not None
                else hold_m
                if hold_m is not None
                else rows["alt_m"].iloc[0]
            )
            if completed:
                assert end["t_s"] - rows["t_s"].iloc[0] >= phase.duration_s - 0.02
                assert abs(end["alt_m"] - hold_m) <= ALT_TOLERANCE_M
        if isinstance(phase, Turn) and completed:
            turned = _turned_deg(truth.iloc[rows.index[0] : rows.index[-1] + 2])[-1]
            assert abs(turned - phase.turn_deg) <= HEADING_TOLERANCE_DEG
        if isinstance(phase, Heading) and completed:
            assert (
                abs((end["heading_deg"] - phase.heading_deg + 180.0) % 360.0 - 180.0)
                <= HEADING_TOLERANCE_DEG
            )
