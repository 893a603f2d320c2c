"""Issue 21, kind 5: the live link. A controls packet with a NaN or infinite field is dropped
and counted (a NaN brake would release the parking brake); the keyboard panel turns off the
terminal's flow control (Ctrl-S froze it) and an unknown TERM is one line; Ctrl-C while waiting
for FlightGear exits 130 with nothing written; SIGTERM during a hand flight keeps the run as
Ctrl-C does (README: "Ctrl-C ends a hand-flown run and keeps it")."""

import os
import pty
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from fake_flightgear import FakeFlightGear, ctrls_packet, free_port_pair

from ins_sim.files import tables
from ins_sim.flight.fly import write_flight
from ins_sim.flight.scenario import load_scenario
from ins_sim.live import link, native
from ins_sim.live.session import fly_live

ROOT = Path(__file__).resolve().parent.parent
BIKF = ROOT / "scenarios" / "bikf-circuit.yaml"
SPEED = 30.0
BRAKE_LEFT_OFFSET = 496
"""Of FGNetCtrls version 27 (tests/fake_flightgear.ctrls_packet)."""


def with_field(packet, offset, value):
    packet = bytearray(packet)
    struct.pack_into(">d", packet, offset, value)
    return bytes(packet)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
def test_a_non_finite_control_is_no_control(value):
    packet = with_field(ctrls_packet(brakes=1.0), BRAKE_LEFT_OFFSET, value)
    with pytest.raises(native.NonFinitePacket, match="field brake_left"):
        native.read_ctrls(packet)


def test_the_receiver_drops_and_counts_non_finite_packets():
    port = free_port_pair()
    receiver = link.ControlsReceiver(link.parse_address(str(port)))
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
            good = ctrls_packet(throttle=0.5, brakes=1.0)
            tx.sendto(good, ("127.0.0.1", port + 1))
            for bad in (float("nan"), float("inf")):
                tx.sendto(with_field(good, BRAKE_LEFT_OFFSET, bad), ("127.0.0.1", port + 1))
            time.sleep(0.2)
        assert receiver.poll()
        assert receiver.non_finite == 2
        assert receiver.latest.brake_left == 1.0 and receiver.latest.throttle == 0.5
    finally:
        receiver.close()


def in_a_terminal(code, term="xterm"):
    """Run Python ``code`` with a pseudo-terminal as stdin and stdout; (status, output)."""
    leader, follower = pty.openpty()
    env = {**os.environ, "TERM": term}
    run = subprocess.Popen(
        [sys.executable, "-c", code], stdin=follower, stdout=follower, stderr=follower, env=env
    )
    os.close(follower)
    output = b""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            chunk = os.read(leader, 4096)
        except OSError:
            break
        if not chunk:
            break
        output += chunk
    os.close(leader)
    return run.wait(timeout=30), output.decode(errors="replace")


def test_the_panel_turns_off_flow_control():
    code = (
        "import termios\n"
        "from ins_sim.live import keyboard\n"
        "before = bool(termios.tcgetattr(0)[0] & termios.IXON)\n"
        "keyboard._no_flow_control()\n"
        "print('IXON', before, bool(termios.tcgetattr(0)[0] & termios.IXON))\n"
    )
    status, output = in_a_terminal(code)
    assert status == 0 and "IXON True False" in output, output


def test_an_unknown_terminal_is_one_line():
    code = (
        "import sys\nfrom ins_sim import cli\n"
        "argv = ['fly', 'bikf-circuit', '--pilot', 'keyboard', '--out', '/nonexistent/x']\n"
        "sys.exit(cli.main(argv))\n"
    )
    status, output = in_a_terminal(code, term="no-such-terminal-21")
    lines = [line for line in output.splitlines() if line.strip()]
    assert status == 2, output
    assert lines == [
        line for line in lines if line.startswith("ins_sim: --pilot: keyboard cannot draw")
    ]
    assert "TERM='no-such-terminal-21'" in output and "Traceback" not in output


def test_ctrl_c_while_waiting_for_flightgear_exits_130(tmp_path, run_cli):
    port = free_port_pair()

    def interrupt_once_listening():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
                try:
                    probe.bind(("127.0.0.1", port + 1))
                except OSError:  # the command listens for FlightGear's controls
                    break
            time.sleep(0.05)
        time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt_once_listening, daemon=True).start()
    out = tmp_path / "waited"
    status, _, err = run_cli("fly", BIKF, "--pilot", "fgfs", "--fgfs", port, "--out", out)
    assert status == 130 and "interrupted; nothing written" in err
    assert not out.exists()


def test_sigterm_keeps_a_hand_flown_run(tmp_path):
    port = free_port_pair()
    said = []

    def terminate_once_flying():
        deadline = time.monotonic() + 60
        while "FlightGear answered" not in said and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=terminate_once_flying, daemon=True).start()
    with FakeFlightGear(port, controls=ctrls_packet(throttle=0.0, brakes=1.0)):
        flight = fly_live(
            load_scenario(BIKF), fgfs=str(port), speed=SPEED, pilot="fgfs", say=said.append
        )
    write_flight(flight, tmp_path / "kept")
    end = tables.read_json(tmp_path / "kept" / "run.json")["end"]
    assert end["reason"] == "quit" and end["problem"] == "SIGTERM"
    assert (tmp_path / "kept" / "imu.txt").stat().st_size > 0
