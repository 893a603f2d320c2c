"""The pilot without JSBSim: the signs of its loops and the envelope it guards, on states made
by hand (SI, jsbsim_fdm.FIELDS order) and a recording stand-in for the flight model."""

import math

import pytest
from standins import RecordingFdm, state

from ins_sim.flight.aircraft import load_aircraft
from ins_sim.flight.phases import Level, Takeoff, Turn
from ins_sim.flight.pilot import FlightError, Pilot

DT_S = 0.01


AIRBORNE = dict(alt_m=1000.0, h_agl_m=800.0, vc_mps=120.0, wow=0.0, theta_rad=math.radians(3.0))
LEVEL = Level(name="cruise", duration_s=1000.0, alt_m=1000.0)


def _pilot_in_the_air(phases=(LEVEL,)):
    """A pilot that has flown a take-off and is now in ``phases``, airborne."""
    fdm = RecordingFdm()
    takeoff = Takeoff(
        name="take-off",
        throttle=0.95,
        pitch_deg=6.5,
        until_agl_m=100.0,
        max_s=100.0,
    )
    pilot = Pilot(load_aircraft("737"), (takeoff,) + tuple(phases), fdm, DT_S)
    t = 0.0
    for _ in range(100):
        pilot.step(state(**AIRBORNE), t)
        t += DT_S
    assert pilot.airborne and pilot.phase_name == phases[0].name
    return pilot, fdm, t


def test_takeoff_releases_brakes_sets_thrust_and_rotates_nose_up():
    fdm = RecordingFdm()
    ac = load_aircraft("737")
    takeoff = Takeoff(
        name="take-off",
        throttle=0.95,
        pitch_deg=6.5,
        until_agl_m=100.0,
        max_s=100.0,
    )
    pilot = Pilot(ac, (takeoff,), fdm, DT_S)
    pilot.step(state(wow=1.0, vc_mps=10.0, h_agl_m=1.1), 0.0)
    assert (
        fdm.last["brakes"] == 0.0 and fdm.last["throttle"] == 0.95 and fdm.last["elevator"] == 0.0
    )
    pilot.step(state(wow=1.0, vc_mps=ac.rotate_speed_mps + 1.0, h_agl_m=1.1), DT_S)
    assert fdm.last["elevator"] < 0.0


def test_loops_push_the_right_way():
    pilot, fdm, t = _pilot_in_the_air()
    pilot.step(state(**dict(AIRBORNE, alt_m=950.0)), t)
    assert fdm.last["elevator"] < 0.0, "below the held height: nose-up (negative) elevator"
    pilot.step(state(**dict(AIRBORNE, gamma_rad=math.radians(-4.0))), t + DT_S)
    assert fdm.last["aileron"] > 0.0, "left wing down: roll right"
    pilot.step(state(**dict(AIRBORNE, vc_mps=100.0)), t + 2 * DT_S)
    assert fdm.last["throttle"] == load_aircraft("737").cruise_throttle_max


def test_turn_banks_toward_the_turn():
    turn = Turn(name="right", turn_deg=90.0, bank_deg=12.0, max_s=300.0)
    pilot, fdm, t = _pilot_in_the_air((turn,))
    pilot.step(state(**AIRBORNE), t)
    assert fdm.last["aileron"] > 0.0


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(alpha_rad=math.radians(16.0)), "stall: angle of attack 16.0 deg"),
        (dict(wow=1.0), "ground contact at 120.0 m/s after lift-off"),
        (dict(alt_m=math.nan), "state is NaN"),
        (dict(gamma_rad=math.radians(40.0)), "left the envelope: pitch 3.0 deg, bank 40.0 deg"),
        (dict(vc_mps=50.0), "airspeed 50.0 m/s below the envelope's 65 m/s"),
    ],
)
def test_envelope_violations_end_the_flight_naming_phase_and_time(change, message):
    pilot, _, t = _pilot_in_the_air()
    with pytest.raises(FlightError) as info:
        pilot.step(state(**dict(AIRBORNE, **change)), t)
    assert info.value.phase == "cruise" and info.value.t_s == t
    assert message in str(info.value) and "phase 'cruise' at t = " in str(info.value)


def test_a_phase_out_of_time_fails():
    turn = Turn(name="slow turn", turn_deg=90.0, bank_deg=12.0, max_s=1.0)
    pilot, _, t = _pilot_in_the_air((turn,))
    with pytest.raises(
        FlightError,
        match=r"phase 'slow turn' at t = .* target not reached in 1 s: heading 90.0 deg short",
    ):
        for k in range(200):
            pilot.step(state(**AIRBORNE), t + k * DT_S)
