"""The real FlightGear, where it is installed (skipped elsewhere, CI included): fgfs started
headless (Xvfb, a D-Bus session, its own HOME), fed by ``replay`` and then flown with
``fly --pilot fgfs``, watched through its property server (telnet).

Compared with: the aircraft at rest (throttle and elevator set in FlightGear's property tree
move the project's aircraft down the runway, and FlightGear shows it there), and the run's
truth.csv (the position FlightGear reports while ``replay`` streams lies on the truth track).
A screenshot of the 3D window is saved (xwd, decoded here); INS_SIM_SCREENSHOT=PATH copies
it there (the README's docs/flightgear.png).

Order matters: fgfs left without packets after it answers may crash, and its property
server stalls while it loads scenery. So the hand-flown run starts the moment fgfs answers
(it streams the aircraft at rest while it waits for FlightGear's controls), its alignment at
HAND_SPEED gives fgfs time to load its scenery, and the replay follows it at once.
"""

import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
from fake_flightgear import free_port_pair
from flights import SCENARIOS, flown

from ins_sim.files import tables

FGFS = shutil.which("fgfs") or shutil.which("/usr/games/fgfs")
TOOLS = {"fgfs": FGFS, **{t: shutil.which(t) for t in ("Xvfb", "dbus-run-session", "xwd")}}
pytestmark = [
    pytest.mark.skipif(
        not all(TOOLS.values()),
        reason="FlightGear is not installed here (needs "
        + ", ".join(t for t, found in TOOLS.items() if not found)
        + "; apt-get install flightgear xvfb dbus x11-apps)",
    ),
    pytest.mark.xdist_group("flightgear"),
]
BIKF = SCENARIOS / "bikf-circuit.yaml"
ANSWER_S = 600.0
"""FlightGear answers on its property server 20-80 s after start with software rendering on
a loaded machine, minutes on the first start in a new HOME (it builds its navigation cache)."""
HOME = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "ins_sim" / "fgfs-home"
"""FlightGear's own HOME, kept between runs for its navigation cache."""
PROPERTY_TIMEOUT_S = 60.0
"""fgfs answers its property server between frames; a frame can take many seconds while it
loads scenery without a graphics card."""
HAND_SPEED = 3.0
"""The hand-flown run's pace: 60 s of alignment for fgfs to load Keflavik's scenery."""
ON_TRACK_M = 15.0
"""FlightGear reports the position of the last packet it has read: within one packet of the
track's rows at 10x (0.17 s of flight, 8.5 m at 50 m/s) plus its frame's lag."""
WIDTH, HEIGHT = 1024, 768


class PropertyServer:
    """FlightGear's telnet property server: ``get`` a property, ``set`` one."""

    def __init__(self, port, timeout_s=PROPERTY_TIMEOUT_S):
        self.socket = socket.create_connection(("127.0.0.1", port), timeout=timeout_s)
        self.buffer = b""

    def _line(self):
        while b"\n" not in self.buffer:
            chunk = self.socket.recv(4096)
            if not chunk:
                raise ConnectionError("FlightGear closed its property server")
            self.buffer += chunk
        line, _, self.buffer = self.buffer.partition(b"\n")
        return line.decode(errors="replace").strip()

    def get(self, prop):
        self.socket.sendall(f"get {prop}\r\n".encode())
        while True:
            found = re.search(r"=\s*'([^']*)'", self._line())
            if found:
                return found.group(1)

    def set(self, prop, value):
        self.socket.sendall(f"set {prop} {value}\r\n".encode())
        self.get(prop)

    def close(self):
        self.socket.close()


def _free_display():
    for n in range(90, 140):
        if not Path(f"/tmp/.X{n}-lock").exists() and not Path(f"/tmp/.X11-unix/X{n}").exists():
            return f":{n}"
    raise RuntimeError("no free X display")


def read_xwd(path):
    """An (h, w, 3) uint8 image of an xwd dump (X Window Dump, ZPixmap, 32 bits a pixel):
    a header of 25 big-endian words, the window name, ncolours 12-byte colour entries, then
    the pixels, split by the header's red, green and blue masks."""
    data = Path(path).read_bytes()
    h = struct.unpack(">25I", data[:100])
    header_size, version, pixmap_format, width, height = h[0], h[1], h[2], h[4], h[5]
    byte_order, bytes_per_line, masks, ncolors = h[7], h[12], h[14:17], h[19]
    assert version == 7 and pixmap_format == 2 and bytes_per_line == 4 * width
    pixels = np.frombuffer(
        data,
        dtype="<u4" if byte_order == 0 else ">u4",
        count=height * width,
        offset=header_size + 12 * ncolors,
    ).reshape(height, width)
    return np.stack([(pixels & m) >> (int(m).bit_length() - 8) for m in masks], axis=-1).astype(
        np.uint8
    )


@pytest.fixture(scope="module")
def flightgear(tmp_path_factory):
    """A headless fgfs reading FDM packets on a port, sending its controls to port + 1, its
    property server on a third, and the hand-flown run started the moment it answers;
    yields (fdm port, PropertyServer, X display, the hand-flown run's process and folder)."""
    flown("bikf-circuit")  # the replay's run, flown before fgfs starts
    tmp = tmp_path_factory.mktemp("fgfs")
    HOME.mkdir(parents=True, exist_ok=True)
    (HOME / ".fgfs" / "fgfs_lock.pid").unlink(missing_ok=True)
    display = _free_display()
    port = free_port_pair()
    telnet = free_port_pair()
    env = dict(os.environ, DISPLAY=display, HOME=str(HOME))
    xvfb = subprocess.Popen(
        ["Xvfb", display, "-screen", "0", f"{WIDTH}x{HEIGHT}x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    log = tmp / "fgfs.log"
    fgfs = hand = None
    try:
        time.sleep(1.0)
        fgfs = subprocess.Popen(
            [
                "dbus-run-session",
                "--",
                FGFS,
                "--aircraft=c172p",
                "--fdm=null",
                f"--native-fdm=socket,in,60,127.0.0.1,{port},udp",
                f"--native-ctrls=socket,out,50,127.0.0.1,{port + 1},udp",
                f"--telnet=socket,bi,10,127.0.0.1,{telnet},tcp",
                "--lat=63.98504419",
                "--lon=-22.59238152",
                "--heading=270.02",
                "--timeofday=noon",
                "--disable-terrasync",
                "--disable-real-weather-fetch",
                "--disable-sound",
                f"--geometry={WIDTH}x{HEIGHT}",
            ],
            env=env,
            stdout=log.open("w"),
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        deadline = time.monotonic() + ANSWER_S
        while True:
            assert fgfs.poll() is None, f"fgfs exited ({fgfs.returncode}); see {log}"
            try:
                with socket.create_connection(("127.0.0.1", telnet), timeout=1.0):
                    break
            except OSError:
                assert time.monotonic() < deadline, f"fgfs never answered; see {log}"
                time.sleep(0.5)
        hand_dir = tmp / "hand"
        hand = _ins_sim(
            "fly",
            str(BIKF),
            "--pilot",
            "fgfs",
            "--fgfs",
            str(port),
            "--speed",
            f"{HAND_SPEED:g}",
            "--duration-s",
            "14",
            "--out",
            str(hand_dir),
        )
        server = PropertyServer(telnet)
        yield port, server, display, hand, hand_dir
        server.close()
    finally:
        if hand is not None and hand.poll() is None:
            hand.kill()
        for process in (fgfs, xvfb):  # session leaders: their group holds fgfs, dbus-daemon
            if process is not None:
                _end_group(process)


def _end_group(process):
    """End the process group of ``process`` (started with start_new_session): TERM, a wait
    for its leader, then KILL to whatever of the group is left."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            return
        try:
            process.wait(20)
        except subprocess.TimeoutExpired:
            pass


def _ins_sim(*args):
    return subprocess.Popen(
        [sys.executable, "-m", "ins_sim", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def _position(server):
    return (
        float(server.get("/position/latitude-deg")),
        float(server.get("/position/longitude-deg")),
        float(server.get("/position/altitude-ft")) * 0.3048,
    )


def _distance_m(position, truth):
    lat, lon, alt = position
    north = np.radians(lat - truth["lat_deg"].to_numpy()) * 6.371e6
    east = np.radians(lon - truth["lon_deg"].to_numpy()) * 6.371e6 * np.cos(np.radians(lat))
    return np.sqrt(north**2 + east**2 + (alt - truth["alt_m"].to_numpy()) ** 2)


def _screenshot(display, path):
    subprocess.run(["xwd", "-root", "-silent", "-display", display, "-out", str(path)], check=True)


def test_flightgear_flies_the_projects_aircraft_and_shows_a_replay(flightgear, tmp_path):
    port, server, display, hand, hand_dir = flightgear
    server.set("/sim/current-view/view-number", 1)  # the helicopter view, from outside
    for prop in ("brake-parking", "brake-left", "brake-right"):
        server.set(f"/controls/gear/{prop}", 0)
    server.set("/controls/engines/engine/throttle", 1.0)
    server.set("/controls/flight/elevator", -0.1)
    hand_output = hand.communicate(timeout=900)[0]
    assert hand.returncode == 0, hand_output
    _, run_dir = flown("bikf-circuit")
    replay = _ins_sim("replay", str(run_dir), "--fgfs", str(port), "--speed", "10")
    rolled = _position(server)
    reported = []
    shot = tmp_path / "flightgear.xwd"
    try:
        started = time.monotonic()
        while replay.poll() is None:
            reported.append((time.monotonic() - started, _position(server)))
            if not shot.exists() and time.monotonic() - started > 24.0:  # climbing out
                _screenshot(display, shot)
            time.sleep(1.0)
        output = replay.communicate()[0]
    finally:
        if replay.poll() is None:
            replay.kill()
    assert replay.returncode == 0, output

    settings = tables.read_json(hand_dir / "run.json")
    hand_truth = tables.read_csv(hand_dir / "truth.csv")
    start = hand_truth.iloc[:1]
    last = hand_truth.iloc[-1]
    run_m = _distance_m((last["lat_deg"], last["lon_deg"], last["alt_m"]), start)[0]
    print(hand_output)
    print(
        f"hand-flown: {run_m:.1f} m down the runway at {last['vc_mps']:.1f} m/s; FlightGear "
        f"showed the aircraft {_distance_m(rolled, start)[0]:.1f} m from the threshold"
    )
    assert settings["pilot"] == "fgfs" and settings["end"]["reason"] == "duration", settings
    assert run_m > 100.0 and last["vc_mps"] > 15.0
    assert _distance_m(rolled, start)[0] > 100.0, "FlightGear showed the roll"

    truth = tables.read_csv(run_dir / "truth.csv")
    print(output)
    print(
        "FlightGear reported during the replay (s after its start, lat, lon, alt m, off track m):"
    )
    for t_s, position in reported:
        print(
            f"  {t_s:6.1f} {position[0]:.7f} {position[1]:.7f} {position[2]:8.2f} "
            f"{_distance_m(position, truth).min():7.2f}"
        )
    off_track = [_distance_m(p, truth).min() for _, p in reported]
    assert len(reported) >= 5 and max(off_track) < ON_TRACK_M, off_track
    assert max(_distance_m(p, truth[:1]).min() for _, p in reported) > 1000.0, "it followed"

    image = read_xwd(shot)
    png = tmp_path / "flightgear.png"
    matplotlib.image.imsave(png, image)
    if os.environ.get("INS_SIM_SCREENSHOT"):
        shutil.copyfile(png, os.environ["INS_SIM_SCREENSHOT"])
    assert image.shape == (HEIGHT, WIDTH, 3) and image.std() > 10.0, "a picture, not a blank"
