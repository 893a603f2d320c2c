"""The parts of ins_sim.live without a flight: the packets against FlightGear's published
layouts (decoded and encoded by tests/fake_flightgear.py), the pacing rule against its
closed form, the addresses and flags a user gives, the crash rules of a hand-flown run on
states made by hand, and the keyboard panel's text."""

import math

import numpy as np
import pytest
from fake_flightgear import FGNETFDM_V24, ctrls_packet
from standins import RecordingFdm, state

from ins_sim.cli import main
from ins_sim.constants import FT_M, KT_MPS
from ins_sim.exceptions import InputError
from ins_sim.flight.aircraft import load_aircraft
from ins_sim.flight.hand import CRASH_SINK_MPS, Controls, HandPilot
from ins_sim.flight.jsbsim_fdm import FIELD
from ins_sim.flight.pilot import FlightError
from ins_sim.flight.scenario import Start
from ins_sim.live import cockpit, keyboard, link, native, pacing, packets


def test_a_state_packet_reads_back_in_flightgears_units():
    s = state(
        lat_rad=math.radians(63.985),
        lon_rad=math.radians(-22.59),
        alt_m=300.0,
        psi_rad=math.radians(-250.0),  # the manual's psi: aviation heading 250 deg
        theta_rad=math.radians(4.0),
        gamma_rad=math.radians(-10.0),
        v_east_mps=-40.0,
        v_north_mps=-15.0,
        v_up_mps=2.0,
        vc_mps=45.0,
        h_agl_m=253.0,
        mass_kg=1000.0,
        force_z3_n=9810.0,
    )
    previous = list(s)
    previous[FIELD["psi_rad"]] += math.radians(0.02)
    cockpit_now = {"rudder": 0.25, "elevator": -0.1, "engine_rpm": 2300.0}
    p = np.frombuffer(packets.state_packet(s, previous, 0.01, 1, cockpit_now), FGNETFDM_V24)[0]
    assert p["version"] == 24 and p["num_engines"] == 1 and p["eng_state"][0] == 2
    assert math.degrees(p["latitude"]) == pytest.approx(63.985, abs=1e-12)
    assert math.degrees(p["longitude"]) == pytest.approx(-22.59, abs=1e-12)
    assert p["altitude"] == 300.0 and p["agl"] == pytest.approx(253.0)
    assert math.degrees(p["psi"]) == pytest.approx(250.0, abs=1e-4)
    assert math.degrees(p["phi"]) == pytest.approx(-10.0, abs=1e-5)
    assert math.degrees(p["psidot"]) == pytest.approx(2.0, rel=1e-4), "heading grows 0.02 deg"
    assert p["vcas"] == pytest.approx(45.0 / KT_MPS, rel=1e-6)
    assert p["v_north"] == pytest.approx(-15.0 / FT_M, rel=1e-6)
    assert p["v_down"] == pytest.approx(-2.0 / FT_M, rel=1e-6)
    assert p["A_Z_pilot"] == pytest.approx(-9.81 / FT_M, rel=1e-6), "1 g up reads -g along Z down"
    assert p["rudder"] == pytest.approx(-0.25) and p["elevator"] == pytest.approx(-0.1)
    assert p["rpm"][0] == pytest.approx(2300.0)


def test_the_packet_layout_is_flightgears():
    assert native.FDM_STRUCT.size == FGNETFDM_V24.itemsize == native.FDM_BYTES
    with pytest.raises(KeyError):
        native.fdm_packet({"lattitude": 1.0})


def test_controls_of_a_flightgear_packet_take_jsbsims_signs():
    net = native.read_ctrls(
        ctrls_packet(aileron=0.3, elevator=-0.2, rudder=0.4, flaps=0.5, throttle=0.8, brakes=0.0)
    )
    assert net.gear_down and (net.aileron, net.elevator, net.rudder) == (0.3, -0.2, 0.4)
    c = cockpit.controls_of(net)
    assert c == Controls(
        elevator=-0.2, aileron=0.3, rudder=-0.4, throttle=0.8, brakes=0.0, flaps=0.5
    )
    with pytest.raises(native.PacketError, match="version 26"):
        native.read_ctrls(b"\x00\x00\x00\x1a" + bytes(740))
    with pytest.raises(native.PacketError, match="408 bytes"):
        native.read_ctrls(bytes(408))


@pytest.mark.parametrize("speed", [0.3, 0.5, 0.61, 1.0, 1.25, 7.0, 30.0, 333.0, 1000.0])
def test_packet_rate_stays_within_30_to_60_a_second(speed):
    every = pacing.samples_per_packet(100.0, speed)
    assert 30.0 - 1e-9 <= 100.0 * speed / every <= 60.0 + 1e-9
    assert every == 1 or 100.0 * speed / (every - 1) > 60.0, "the fewest samples between"


def test_the_pacer_holds_sample_times_to_the_wall_clock():
    now = [100.0]
    slept = []

    def sleep(s):
        slept.append(s)
        now[0] += s

    pacer = pacing.Pacer(4.0, clock=lambda: now[0], sleep=sleep)
    assert pacer.wait(30.0) == 0.0
    assert pacer.wait(32.0) == 0.0 and slept == [0.5], "2 s of flight at 4x: 0.5 s"
    now[0] += 3.0
    assert pacer.wait(33.0) == pytest.approx(2.75), "late, not skipped"


@pytest.mark.parametrize(
    "speed, message", [(0.1, "0.3 to 1000"), (1e4, "0.3 to 1000"), (float("nan"), "a number")]
)
def test_bad_speeds_are_refused(speed, message):
    with pytest.raises(InputError, match=message):
        pacing.check_speed(speed)


def test_addresses_and_the_fgfs_command_line():
    a = link.parse_address("5500")
    assert (a.host, a.port, a.local, a.controls_port) == ("127.0.0.1", 5500, "127.0.0.1", 5501)
    assert link.parse_address("localhost:6000").host == "127.0.0.1"
    for bad in ("55", "host:", "127.0.0.1:65535", "no-such-host.invalid:5500"):
        with pytest.raises(InputError):
            link.parse_address(bad)
    words = link.fgfs_command("c172p", a, Start(63.9, -22.6, 46.6, 270.0), controls=True)
    assert words[:4] == [
        "fgfs",
        "--aircraft=c172p",
        "--fdm=null",
        "--native-fdm=socket,in,60,127.0.0.1,5500,udp",
    ]
    assert "--native-ctrls=socket,out,50,127.0.0.1,5501,udp" in words
    assert "--lat=63.90000000" in words and "--heading=270" in words


def test_a_busy_controls_port_is_a_one_line_error():
    a = link.parse_address("127.0.0.1:5600")
    first = link.ControlsReceiver(a)
    try:
        with pytest.raises(InputError, match="cannot listen for FlightGear's controls"):
            link.ControlsReceiver(a)
    finally:
        first.close()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["fly", "bikf-circuit", "--pilot", "fgfs"], "--pilot: fgfs flies from FlightGear"),
        (["fly", "bikf-circuit", "--speed", "2"], "--speed: a scripted flight is paced"),
        (["fly", "bikf-circuit", "--fgfs", "1", "--speed", "2"], "--fgfs: '1': expected"),
        (["fly", "bikf-circuit", "--fgfs", "5500", "--speed", "0.1"], "--speed: 0.1: expected"),
        (["replay", "runs/none"], "replay: give --fgfs"),
        (["replay", "no/such/run", "--fgfs", "5500"], "no/such/run: no such run directory"),
    ],
)
def test_bad_live_flags_end_with_one_line(argv, message, capsys, tmp_path):
    assert main([*argv, *(["--out", str(tmp_path / "r")] if argv[0] == "fly" else [])]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err


C172P = load_aircraft("c172p")
ROLLING = dict(alt_m=48.0, h_agl_m=C172P.cg_height_m, wow=1.0, vc_mps=20.0)
FLYING = dict(alt_m=100.0, h_agl_m=50.0, wow=0.0, vc_mps=40.0)


def test_the_hand_pilot_applies_the_controls_clipped_and_notes_the_liftoff():
    fdm = RecordingFdm()
    controls = [Controls(elevator=-2.0, throttle=1.5, brakes=float("nan"), flaps=0.5)]
    pilot = HandPilot(C172P, fdm, lambda: controls[0], "test")
    pilot.step(state(**ROLLING), 210.0)
    assert fdm.last == dict(
        elevator=-1.0, aileron=0.0, rudder=0.0, throttle=1.0, brakes=0.0, flaps=0.5, gear_down=True
    )
    for k in range(60):
        pilot.step(state(**FLYING), 215.0 + k * 0.01)
    assert pilot.liftoff_s == 215.0 and pilot.liftoff_speed_mps == 40.0
    assert pilot.phase_name == "hand-flown" and pilot.phase_starts == [("hand-flown", 210.0)]


@pytest.mark.parametrize(
    "last, message",
    [
        (dict(ROLLING, v_up_mps=-(CRASH_SINK_MPS + 0.5)), "touchdown sinking at 3.5 m/s"),
        (dict(FLYING, h_agl_m=0.5), "the airframe hit the ground"),
        (dict(FLYING, alt_m=math.nan), "NaN"),
    ],
)
def test_a_crash_ends_a_hand_flown_flight(last, message):
    pilot = HandPilot(C172P, RecordingFdm(), Controls, "test")
    for k in range(100):
        pilot.step(state(**FLYING), 220.0 + k * 0.01)
    with pytest.raises(FlightError, match=message):
        pilot.step(state(**last), 221.0)


LIMIT_SINK_FPS = 10.0
"""The limit descent velocity at touchdown of light aeroplanes' landing gear, 10 ft/s
(14 CFR 23.473(d)); a touchdown faster than that is a crash."""
LANDING = Controls(elevator=-0.3, aileron=0.1, rudder=-0.2, throttle=0.05, brakes=0.7, flaps=1.0)


def landed(sink_mps):
    """A HandPilot after a second in the air and a touchdown sinking at ``sink_mps``, the
    person holding LANDING from the touchdown on; (pilot, its flight model)."""
    fdm = RecordingFdm()
    held = [Controls()]
    pilot = HandPilot(C172P, fdm, lambda: held[0], "test")
    for k in range(100):
        pilot.step(state(**FLYING), 220.0 + k * 0.01)
    held[0] = LANDING
    pilot.step(state(**dict(ROLLING, v_up_mps=-sink_mps)), 221.0)
    return pilot, fdm


@pytest.mark.parametrize("sink_fps", [5.0, 9.9])
def test_a_gentle_touchdown_is_no_crash(sink_fps):
    """Below the limit sink rate the touchdown is a landing: no FlightError, the person's
    controls reach the flight model, the lift-off stays the one before, and the pilot knows
    it is on the ground: rolling on, even with a jolt faster than the limit, is no new
    touchdown, while taking off and touching down that fast again is."""
    pilot, fdm = landed(sink_fps * FT_M)
    assert fdm.last == dict(
        elevator=-0.3, aileron=0.1, rudder=-0.2, throttle=0.05, brakes=0.7, flaps=1.0,
        gear_down=True,
    )  # fmt: skip
    assert pilot.liftoff_s == 220.0 and pilot.phase_starts == [("hand-flown", 220.0)]
    hard = dict(ROLLING, v_up_mps=-2.0 * LIMIT_SINK_FPS * FT_M)
    for k in range(10):
        pilot.step(state(**hard), 221.01 + k * 0.01)  # on the ground already: no touchdown
    for k in range(100):
        pilot.step(state(**FLYING), 222.0 + k * 0.01)
    with pytest.raises(FlightError, match="touchdown sinking at 6.1 m/s"):
        pilot.step(state(**hard), 223.0)


@pytest.mark.parametrize("sink_fps", [10.1, 12.0])
def test_a_touchdown_faster_than_the_gear_takes_is_a_crash(sink_fps):
    """The twin of the gentle touchdown just above the limit sink rate: a crash, the time and
    the sink rate named."""
    with pytest.raises(FlightError, match=f"touchdown sinking at {sink_fps * FT_M:.1f} m/s"):
        landed(sink_fps * FT_M)
    assert LIMIT_SINK_FPS * FT_M == pytest.approx(CRASH_SINK_MPS, abs=0.01)


def test_the_panel_shows_the_instruments_the_keys_and_the_pitch_warning():
    panel = keyboard.KeyboardPanel(None, "bikf-circuit", align_end_s=210.0)
    for key in [ord("+")] * 3 + [keyboard.curses.KEY_DOWN] * 3 + [ord("b")]:
        panel.press(key)
    assert panel.controls() == Controls(elevator=-0.15, throttle=0.15, brakes=0.0)
    climbing = state(**dict(FLYING, theta_rad=math.radians(16.0)))
    text = "\n".join(line for line, _ in panel.lines(climbing, 250.0))
    for label in ("pitch", "bank", "heading", "airspeed", "altitude", "vertical speed"):
        assert label in text
    assert "WARNING: PITCH +16.0 DEG, ABOVE 15 DEG" in text and "thrust     15 %" in text
    level = "\n".join(line for line, _ in panel.lines(state(**FLYING), 250.0))
    assert "WARNING" not in level and "ALIGNING" not in level
    assert "ALIGNING:  10.0 s left" in "\n".join(line for line, _ in panel.lines(climbing, 200.0))
