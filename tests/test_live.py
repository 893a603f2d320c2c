"""Watching and flying live, over loopback: FlightGear's two UDP ends are played by
fake_flightgear (decoder and encoder written from FlightGear's published layouts), the
person by its control packets or by keys sent to the panel under tmux.

What each test compares with:
* the packets of ``fly --fgfs`` and ``replay``: the run's truth.csv (every packet on the
  track, heading and roll those of the track there), the packet count and the wall time the
  pacing rule gives (30-60 packets a second at ``speed`` times real time);
* a run flown with ``--fgfs``: the bytes of the same run flown without it;
* a hand-flown run: its alignment, byte for byte that of the scripted flight of the same
  scenario (controls held during the alignment change nothing), and the whole flight, byte
  for byte that of a flight given the same controls directly (no FlightGear, no keyboard):
  the controls arrive whole, with FlightGear's signs turned into JSBSim's.
"""

import functools
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from fake_flightgear import FakeFlightGear, ctrls_packet, free_port_pair
from flights import SCENARIOS, flown

from ins_sim.app.fly import fly
from ins_sim.cli import main
from ins_sim.files import tables
from ins_sim.flight import fly as flying
from ins_sim.flight.fly import write_flight
from ins_sim.flight.hand import Controls, HandPilot
from ins_sim.flight.scenario import load_scenario
from ins_sim.live.session import fly_live

BIKF = SCENARIOS / "bikf-circuit.yaml"
GROUP = pytest.mark.xdist_group("bikf-circuit")
"""With the scenario tests of bikf-circuit: its scripted flight is flown once per worker."""
SPEED = 30.0
HAND_S = 18.0
"""Seconds flown by hand after the alignment: full throttle and 15 % nose-up elevator lift
the Cessna off about 15 s after the brakes are let go (measured 15.1 s), and the run ends
before the roll-off the uncorrected propeller torque brings a few seconds later."""
TAKEOFF = Controls(elevator=-0.15, aileron=0.05, rudder=-0.05, throttle=1.0, brakes=0.0)
"""The take-off controls, in JSBSim's signs; FlightGear sends rudder +0.05 (right pedal)."""
EARTH_RADIUS_M = 6.371e6
"""A sphere is enough to measure metres between neighbouring points (0.3 % of the distance)."""
ON_TRACK_M = 1.0
"""A packet is a state at a sample time: it lies on the truth track but for the final state,
one 10 ms sample past the last truth row (0.5 m at 50 m/s); the IMU is at the CG."""
ANGLE_DEG = 0.1
"""Heading and roll against the truth row nearest the packet: at most one sample's turn
(2.4 deg/s in the circuit's turn, 0.02 deg per sample) and float32 rounding (1e-5 deg)."""
LATE_S = 0.01
"""Wall clock slack of the never-early check: the packet's timestamp in the receiving thread."""


def _track_distance_m(decoded, table):
    """(distance to the nearest row (m), index of that row) of each packet."""
    lat = np.radians(table["lat_deg"].to_numpy())
    lon = np.radians(table["lon_deg"].to_numpy())
    alt = table["alt_m"].to_numpy()
    distance = np.empty(len(decoded))
    nearest = np.empty(len(decoded), dtype=int)
    for i, p in enumerate(decoded):
        north = (p["latitude"] - lat) * EARTH_RADIUS_M
        east = (p["longitude"] - lon) * EARTH_RADIUS_M * np.cos(lat)
        d = np.sqrt(north**2 + east**2 + (p["altitude"] - alt) ** 2)
        nearest[i] = int(np.argmin(d))
        distance[i] = d[nearest[i]]
    return distance, nearest


def _angle_deg(a):
    return (np.asarray(a) + 180.0) % 360.0 - 180.0


def _check_on_track(decoded, table):
    distance, nearest = _track_distance_m(decoded, table)
    assert distance.max() < ON_TRACK_M
    heading = np.degrees(decoded["psi"].astype(float))
    assert np.abs(_angle_deg(heading - table["heading_deg"].to_numpy()[nearest])).max() < ANGLE_DEG
    roll = np.degrees(decoded["phi"].astype(float))
    assert np.abs(roll - table["gamma_deg"].to_numpy()[nearest]).max() < ANGLE_DEG
    return nearest


def _packet_rows(rows, speed):
    """The rows a stream of ``rows`` samples sends at ``speed``: every n-th, n the fewest
    samples between packets that keep 100 speed / n at or below 60 a second."""
    every = math.ceil(100.0 * speed / 60.0 - 1e-9)
    assert 30.0 <= 100.0 * speed / every <= 60.0
    return every, list(range(0, rows, every))


def _check_pacing(times, every, speed):
    """Packet i goes out when its sample (i * every) is due at ``speed``: never early."""
    due_s = np.arange(len(times)) * every * 0.01 / speed
    assert (times - times[0] >= due_s - LATE_S).all()
    assert times[-1] - times[0] <= 2.0 * due_s[-1] + 2.0


@pytest.mark.slow
@GROUP
def test_fly_streams_the_flight_to_flightgear_and_writes_the_same_run(tmp_path, capsys):
    port = free_port_pair()
    shown, plain = tmp_path / "shown", tmp_path / "plain"
    common = ["--speed", f"{SPEED:g}", "--duration-s", "30", "--quiet"]
    with FakeFlightGear(port) as fg:
        assert main(["fly", str(BIKF), "--fgfs", str(port), *common, "--out", str(shown)]) == 0
        time.sleep(0.2)
    out = capsys.readouterr().out
    assert f"fgfs --aircraft=c172p --fdm=null --native-fdm=socket,in,60,127.0.0.1,{port},udp" in out
    assert main(["fly", str(BIKF), "--duration-s", "30", "--quiet", "--out", str(plain)]) == 0
    names = sorted(p.name for p in shown.iterdir())
    assert names == sorted(p.name for p in plain.iterdir())
    for name in names:
        assert (shown / name).read_bytes() == (plain / name).read_bytes(), name

    times, decoded = fg.packets()
    truth = tables.read_csv(shown / "truth.csv")
    assert (decoded["version"] == 24).all()
    every, rows = _packet_rows(len(truth) + 1, SPEED)  # the final state has no truth row
    assert len(decoded) == len(rows)
    nearest = _check_on_track(decoded, truth)
    assert nearest[0] == 0 and nearest[-1] == len(truth) - 1
    assert decoded["agl"].max() > 20.0, "the stream shows the climb"
    _check_pacing(times, every, SPEED)


@GROUP
def test_replay_streams_the_truth_or_the_navigation(tmp_path, capsys):
    _, flown_dir = flown("bikf-circuit")
    run_dir = tmp_path / "run"
    shutil.copytree(flown_dir, run_dir)
    truth = tables.read_csv(run_dir / "truth.csv")
    port = free_port_pair()
    speed = 200.0
    with FakeFlightGear(port) as fg:
        assert main(["replay", str(run_dir), "--fgfs", f"127.0.0.1:{port}", "--speed", "200"]) == 0
        time.sleep(0.2)
    assert "--fdm=null" in capsys.readouterr().out
    times, decoded = fg.packets()
    every, rows = _packet_rows(len(truth), speed)
    assert len(decoded) == len(rows) + (rows[-1] != len(truth) - 1)  # the last row always
    nearest = _check_on_track(decoded, truth)
    assert nearest[0] == 0 and nearest[-1] == len(truth) - 1
    _check_pacing(times[: len(rows)], every, speed)

    north = truth[list(tables.NAV_COLUMNS)].copy()
    north["lat_deg"] += 0.001  # a navigation 111 m north of the truth
    tables.write_csv(run_dir / "nav-north.csv", north)
    with FakeFlightGear(port) as fg:
        assert (
            main(["replay", str(run_dir), "--fgfs", str(port), "--speed", "400", "--nav", "north"])
            == 0
        )
        time.sleep(0.2)
    _, decoded = fg.packets()
    on_nav, rows_of = _track_distance_m(decoded, north)
    lat_truth = truth["lat_deg"].to_numpy()[rows_of]
    north_of_truth_m = np.radians(np.degrees(decoded["latitude"]) - lat_truth) * EARTH_RADIUS_M
    assert on_nav.max() < ON_TRACK_M
    assert np.abs(north_of_truth_m - 111.2).max() < 0.1, "111.2 m north of the truth, always"


class DirectControls:
    """A live hook that gives the hand pilot fixed controls: no FlightGear, no pacing."""

    def __init__(self, scenario, controls):
        self.scenario = scenario
        self.controls = controls

    def begin(self, fdm, dt_s):
        return HandPilot(self.scenario.aircraft, fdm, lambda: self.controls, "direct")

    def sample(self, state, t_s):
        return None


@functools.cache
def direct_takeoff():
    """(imu.txt, truth.csv) bytes of bikf-circuit flown HAND_S after the alignment with the
    TAKEOFF controls put straight on the hand pilot."""
    scenario = load_scenario(BIKF)
    flight = flying.fly(scenario, duration_s=HAND_S, live=DirectControls(scenario, TAKEOFF))
    with tempfile.TemporaryDirectory() as tmp:
        flying.write_flight(flight, Path(tmp) / "run")
        return tuple((Path(tmp) / "run" / n).read_bytes() for n in ("imu.txt", "truth.csv"))


def _check_hand_flown(run_dir, pilot):
    settings = tables.read_json(run_dir / "run.json")
    assert settings["pilot"] == pilot and settings["end"]["reason"] == "duration"
    assert settings["liftoff"] is not None and settings["liftoff"]["t_s"] > 210.0
    truth = tables.read_csv(run_dir / "truth.csv")
    assert (truth["h_agl_m"] > 3.0).any(), "the aircraft left the runway"
    align_rows = 180 * 100
    _, scripted_dir = flown("bikf-circuit")
    for name, header in (("imu.txt", 0), ("truth.csv", 1)):
        ours = (run_dir / name).read_bytes().splitlines()
        theirs = (scripted_dir / name).read_bytes().splitlines()
        assert ours[: header + align_rows] == theirs[: header + align_rows], name
    assert (run_dir / "imu.txt").read_bytes() == direct_takeoff()[0]
    assert (run_dir / "truth.csv").read_bytes() == direct_takeoff()[1]


@pytest.mark.slow
@GROUP
def test_flying_from_a_fake_flightgear_cockpit(tmp_path):
    """Take-off controls sent from the start: held during the alignment, flown after it."""
    port = free_port_pair()
    packet = ctrls_packet(aileron=0.05, elevator=-0.15, rudder=0.05, throttle=1.0, brakes=0.0)
    lines = []
    with FakeFlightGear(port, controls=packet) as fg:
        fly(
            load_scenario(BIKF),
            tmp_path / "hand",
            fgfs=f"127.0.0.1:{port}",
            speed=SPEED,
            pilot="fgfs",
            duration_s=HAND_S,
            say=lines.append,
        )
    assert fg.received, "the cockpit saw the flight"
    assert any(line.startswith("alignment over at t = 210.0 s") for line in lines)
    assert any("--native-ctrls=socket,out,50,127.0.0.1," in line for line in lines)
    _check_hand_flown(tmp_path / "hand", "fgfs")


def _fly_from_cockpit(port, say, duration_s=None, lost_s=0.5):
    """bikf-circuit flown live from FlightGear's cockpit at 127.0.0.1:port, SPEED times real
    time, pausing after lost_s of FlightGear's silence."""
    return fly_live(
        load_scenario(BIKF),
        fgfs=str(port),
        speed=SPEED,
        pilot="fgfs",
        duration_s=duration_s,
        say=say,
        controls_lost_s=lost_s,
    )


def _restarted_flightgear(port, packet, first_s, silent_s, done):
    """A FlightGear that sends ``packet`` for first_s, falls silent (its sockets closed) for
    silent_s, then comes back as a new process would (new sockets) until ``done`` is set."""
    with FakeFlightGear(port, controls=packet, controls_for_s=first_s):
        time.sleep(first_s)
    time.sleep(silent_s)
    with FakeFlightGear(port, controls=packet):
        done.wait(60)


@pytest.mark.slow
@GROUP
def test_flightgear_falling_silent_pauses_the_flight_and_a_restart_resumes_it(tmp_path):
    """FlightGear quits 3 s (wall) into the flight and a new one answers 2 s later: the flight
    paused meanwhile (its clock held), so the run is byte for byte the one flown without the
    pause, and the person was told how to restart FlightGear."""
    port = free_port_pair()
    packet = ctrls_packet(aileron=0.05, elevator=-0.15, rudder=0.05, throttle=1.0, brakes=0.0)
    done = threading.Event()
    fake = threading.Thread(target=_restarted_flightgear, args=(port, packet, 3.0, 2.0, done))
    fake.start()
    lines = []
    try:
        flight = _fly_from_cockpit(port, lines.append, duration_s=HAND_S)
    finally:
        done.set()
        fake.join(10)
    text = "\n".join(lines)
    assert "the flight is paused at t = " in text and "--native-ctrls=socket,out,50," in text
    assert "FlightGear answered after " in text and "the flight goes on from t = " in text
    write_flight(flight, tmp_path / "hand")
    _check_hand_flown(tmp_path / "hand", "fgfs")


def _flightgear_restarted_in_flight(port, packet, over, done):
    """A FlightGear that sends ``packet`` until ``over`` is set (the alignment's end), falls
    silent for 0.6 s (wall), then comes back as a new fgfs does: its own start's controls
    (throttle closed, parking brake set) for 0.3 s, then ``packet`` again (the person moving
    the controls) until ``done`` is set."""
    with FakeFlightGear(port, controls=packet):
        over.wait(60)
    time.sleep(0.6)
    with FakeFlightGear(port, controls=ctrls_packet(throttle=0.0, brakes=1.0)) as fg:
        time.sleep(0.3)
        fg.controls = packet
        done.wait(60)


@pytest.mark.slow
@GROUP
def test_a_restarted_flightgear_s_own_controls_wait_for_the_person(tmp_path):
    """FlightGear falls in the hand-flown part and a new fgfs answers with its start's
    controls (throttle closed, brakes set): the flight goes on with the controls it had until
    FlightGear's change, so the run is byte for byte the take-off flown without the pause (the
    new fgfs's controls taken at once would close the throttle and set the brakes for about
    9 s of the 18)."""
    port = free_port_pair()
    packet = ctrls_packet(aileron=0.05, elevator=-0.15, rudder=0.05, throttle=1.0, brakes=0.0)
    over, done = threading.Event(), threading.Event()
    fake = threading.Thread(target=_flightgear_restarted_in_flight, args=(port, packet, over, done))
    fake.start()
    lines = []

    def say(line):
        lines.append(line)
        if line.startswith("alignment over"):
            over.set()

    try:
        flight = _fly_from_cockpit(port, say, duration_s=HAND_S, lost_s=0.2)
    finally:
        over.set()
        done.set()
        fake.join(10)
    write_flight(flight, tmp_path / "hand")
    _check_hand_flown(tmp_path / "hand", "fgfs")
    text = "\n".join(lines)
    assert "with the controls it had until you move one in FlightGear" in text, text


@GROUP
def test_a_sigterm_while_paused_ends_the_run_and_keeps_it(tmp_path):
    port = free_port_pair()

    def say(line):
        if "the flight is paused" in line:
            os.kill(os.getpid(), signal.SIGTERM)

    with FakeFlightGear(port, controls=ctrls_packet(throttle=1.0), controls_for_s=0.5):
        flight = _fly_from_cockpit(port, say)
    write_flight(flight, tmp_path / "quit")
    settings = tables.read_json(tmp_path / "quit" / "run.json")
    assert settings["end"]["reason"] == "quit" and settings["end"]["problem"] == "SIGTERM"
    assert settings["end"]["t_s"] < 210.0 and flight.truth["phase"].eq("alignment").all()
    ours = (tmp_path / "quit" / "imu.txt").read_bytes().splitlines()
    theirs = (flown("bikf-circuit")[1] / "imu.txt").read_bytes().splitlines()
    assert 1 < len(ours) < len(theirs) and ours == theirs[: len(ours)]


def _tmux(*args):
    return subprocess.run(["tmux", *args], capture_output=True, text=True, check=False)


def _screen(session):
    return _tmux("capture-pane", "-p", "-t", session).stdout


def _wait_for(session, text, timeout_s):
    return _wait_for_all(session, (text,), timeout_s)


def _wait_for_all(session, texts, timeout_s):
    """The screen once it shows every one of ``texts``: curses draws the panel line by line,
    and a capture between two lines holds only its top (CI saw "ALIGNING" without the
    controls' lines once)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        screen = _screen(session)
        if all(text in screen for text in texts):
            return screen
        time.sleep(0.1)
    missing = [text for text in texts if text not in _screen(session)]
    raise AssertionError(f"{missing!r} never shown; the screen:\n{_screen(session)}")


@pytest.mark.slow
@GROUP
@pytest.mark.skipif(
    shutil.which("tmux") is None, reason="tmux is not installed (.ci/run installs it)"
)
def test_keyboard_panel_under_tmux_flies_a_takeoff(tmp_path):
    session = f"ins_sim_test_{os.getpid()}"
    out = tmp_path / "keys"
    command = (
        f"{sys.executable} -m ins_sim fly {BIKF} --pilot keyboard --speed {SPEED:g} "
        f"--duration-s {HAND_S:g} --out {out}; echo EXIT=$?; sleep 60"
    )
    env = {k: v for k, v in os.environ.items() if k != "TMUX"}
    started = subprocess.run(
        ["tmux", "new-session", "-d", "-s", session, "-x", "100", "-y", "40", command],
        env=env,
        check=False,
    )
    assert started.returncode == 0
    try:
        instruments = ("pitch", "bank", "heading", "airspeed", "altitude", "vertical speed")
        controls = ("thrust", "elevator", "aileron", "rudder", "brakes ON", "flaps", "q ")
        _wait_for_all(session, ("ALIGNING", *instruments, *controls), 60.0)
        keys = ["b"] + ["+"] * 20 + ["Down"] * 3 + ["Right", "x"]
        _tmux("send-keys", "-t", session, *keys)
        screen = _wait_for(session, "thrust    100 %", 10.0)
        assert "ALIGNING" in screen, "the keys arrived during the alignment"
        assert "brakes off" in screen and "elevator   -15 %" in screen
        screen = _wait_for(session, "EXIT=", 60.0)
        assert "EXIT=0" in screen and "lift-off at t = " in screen
    finally:
        _tmux("kill-session", "-t", session)
    _check_hand_flown(out, "keyboard")
