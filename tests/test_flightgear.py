"""The real FlightGear, where it is installed (skipped elsewhere, CI included): fgfs started
headless (Xvfb, a D-Bus session, its own HOME), fed by ``replay`` and then flown with
``fly --pilot fgfs``, watched through its property server (telnet).

Compared with: the run's truth.csv (the position FlightGear reports while ``replay`` streams
lies on the truth track), and the aircraft at rest (throttle and elevator set in FlightGear's
property tree move the project's aircraft down the runway, and FlightGear shows it there).
A screenshot of the 3D window is saved (xwd, decoded here); INS_SIM_SCREENSHOT=PATH copies
it there (the README's docs/flightgear.png). It runs only with INS_SIM_FLIGHTGEAR=1 (``make
test-flightgear``), not in ``make test``: it needs the machine to itself.

Order matters: fgfs left without packets after it starts may crash, and while it loads its
scenery without a graphics card its main loop (its property server, its controls packets)
stalls for up to half a minute at a time. So the replay starts the moment fgfs listens,
its 180 s of alignment at REPLAY_SPEED feeding fgfs while it loads; the hand-flown run
follows the replay at once, when fgfs runs smoothly.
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
    pytest.mark.skipif(
        os.environ.get("INS_SIM_FLIGHTGEAR") != "1",
        reason="the real FlightGear runs only when asked (make test-flightgear): about 5 minutes "
        "of software rendering that needs the machine to itself; beside the rest of the suite "
        "fgfs stalled for minutes while loading scenery",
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
REPLAY_SPEED = 1.5
"""The replay's pace: 120 s at rest on the threshold while fgfs loads its scenery."""
SHOT_AGL_M = 40.0
"""The screenshot is taken once FlightGear shows the aircraft this high over the runway."""
C172P_TAKEOFF = (
    ("/sim/model/c172p/brake-parking", 0),
    ("/sim/model/c172p/securing/chock", 0),
    ("/sim/model/c172p/securing/chock-visible", 0),
    ("/controls/engines/current-engine/throttle", 1.0),
    ("/controls/flight/elevator", -0.1),
)
"""Brakes off, full throttle, a little nose-up elevator, as FlightGear's c172p takes them: its
parking brake is /sim/model/c172p/brake-parking (or the chocks), which its systems copy to
/controls/gear/brake-parking; its throttle lever is /controls/engines/current-engine/throttle,
copied to /controls/engines/engine/throttle (a value set there directly is overwritten)."""
HAND_SPEED = 5.0
"""The hand-flown run's pace (36 s of alignment)."""
ON_TRACK_M = 15.0
"""FlightGear reports the position of the last packet it has read: within one packet of the
track's rows at 10x (0.17 s of flight, 8.5 m at 50 m/s) plus its frame's lag."""
WIDTH, HEIGHT = 1024, 768
NO_SHADERS = (
    "--prop:/sim/rendering/shader-effects=false",
    "--prop:/sim/rendering/shaders/quality-level=0",
)
"""Without a graphics card Mesa's llvmpipe compiles FlightGear's shaders with LLVM, and that
crashes fgfs (SIGSEGV in free() under llvm::VectorType::get, measured with gdb on Mesa with
LLVM 15) within one to three minutes, packets or none; without shader effects it runs."""
LIGHT_SCENERY = (
    "--disable-random-objects",
    "--disable-random-vegetation",
    "--disable-random-buildings",
    "--disable-clouds",
    "--disable-clouds3d",
    "--disable-ai-traffic",
    "--fog-fastest",
    "--visibility=6000",
)
"""Less to load and draw in software: without these fgfs stopped answering for 200 s when the
replayed aircraft began to roll (scenery loading, measured with the rest of the suite beside
it on 2 cores)."""


class PropertyServer:
    """FlightGear's telnet property server: ``get`` a property, ``set`` one."""

    def __init__(self, port, timeout_s=PROPERTY_TIMEOUT_S):
        self.socket = socket.create_connection(("127.0.0.1", port), timeout=timeout_s)
        self.buffer = b""

    def _line(self):
        """The next line; the prompt "/> ", which ends each answer without a newline, is a
        line of its own."""
        while b"\n" not in self.buffer:
            chunk = self.socket.recv(4096)
            if not chunk:
                raise ConnectionError("FlightGear closed its property server")
            self.buffer = (self.buffer + chunk).replace(b"/> ", b"/>\n")
        line, _, self.buffer = self.buffer.partition(b"\n")
        return line.decode(errors="replace").strip()

    def get(self, prop):
        """The value of ``prop`` as text; answers to earlier, timed-out questions are skipped
        (each answer names its property: ``/a/b = '1.5' (double)``)."""
        self.socket.sendall(f"get {prop}\r\n".encode())
        answer = re.compile(rf"{re.escape(prop)}\s*=\s*'([^']*)'")
        while True:
            found = answer.search(self._line())
            if found:
                return found.group(1)

    def ls(self, folder):
        """{name: text} of the values in ``folder``, read in one answer (one frame)."""
        self.socket.sendall(f"ls {folder}\r\n".encode())
        values = {}
        while True:
            line = self._line()
            if line.startswith("/>"):
                if values:
                    return values
                continue
            found = re.match(r"([\w-]+)\s*=\s*'([^']*)'", line)
            if found:
                values[found.group(1)] = found.group(2)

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
    property server on a third, and the replay of bikf-circuit started the moment it listens;
    yields (fdm port, PropertyServer, X display, the replay's process)."""
    _, run_dir = flown("bikf-circuit")  # flown before fgfs starts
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
    fgfs = replay = None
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
                *NO_SHADERS,
                *LIGHT_SCENERY,
            ],
            env=env,
            stdout=log.open("w"),
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        deadline = time.monotonic() + ANSWER_S
        while True:  # its property server listens: start streaming
            assert fgfs.poll() is None, f"fgfs exited ({fgfs.returncode}); see {log}"
            try:
                with socket.create_connection(("127.0.0.1", telnet), timeout=1.0):
                    break
            except OSError:
                assert time.monotonic() < deadline, f"fgfs never listened; see {log}"
                time.sleep(0.5)
        replay = _ins_sim(
            "replay", str(run_dir), "--fgfs", str(port), "--speed", f"{REPLAY_SPEED:g}"
        )
        server = PropertyServer(telnet)
        while True:  # it listens long before it answers
            try:
                server.get("/sim/time/elapsed-sec")
                break
            except TimeoutError:
                assert fgfs.poll() is None, f"fgfs exited ({fgfs.returncode}); see {log}"
                assert replay.poll() is None, "fgfs answered only after the replay"
                assert time.monotonic() < deadline, f"fgfs never answered; see {log}"
        yield port, server, display, replay
        server.close()
    finally:
        if replay is not None and replay.poll() is None:
            replay.kill()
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
    """FlightGear's position (lat, lon deg, alt m), its three values of one frame."""
    p = server.ls("/position")
    return (
        float(p["latitude-deg"]),
        float(p["longitude-deg"]),
        float(p["altitude-ft"]) * 0.3048,
    )


def _distance_m(position, truth):
    lat, lon, alt = position
    north = np.radians(lat - truth["lat_deg"].to_numpy()) * 6.371e6
    east = np.radians(lon - truth["lon_deg"].to_numpy()) * 6.371e6 * np.cos(np.radians(lat))
    return np.sqrt(north**2 + east**2 + (alt - truth["alt_m"].to_numpy()) ** 2)


def _screenshot(display, path):
    subprocess.run(["xwd", "-root", "-silent", "-display", display, "-out", str(path)], check=True)


def _try_position(server):
    """FlightGear's position, None if its property server stalls past its timeout."""
    try:
        return _position(server)
    except TimeoutError:
        return None


def test_flightgear_shows_a_replay_and_flies_the_projects_aircraft(flightgear, tmp_path):
    port, server, display, replay = flightgear
    _, run_dir = flown("bikf-circuit")
    truth = tables.read_csv(run_dir / "truth.csv")
    server.set("/sim/current-view/view-number", 1)  # the helicopter view, from outside
    reported = []
    shot = tmp_path / "flightgear.xwd"
    while replay.poll() is None:
        position = _try_position(server)
        if position is not None:
            reported.append(position)
            climbing = position[2] > truth["alt_m"].iloc[0] + SHOT_AGL_M
            if climbing and not shot.exists():
                _screenshot(display, shot)
        time.sleep(1.0)
    output = replay.communicate()[0]
    assert replay.returncode == 0, output

    hand_dir = tmp_path / "hand"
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
    try:
        for prop, value in C172P_TAKEOFF:
            server.set(prop, value)
        hand_output = hand.communicate(timeout=600)[0]
    finally:
        if hand.poll() is None:
            hand.kill()
    rolled = _position(server)
    print(output)
    print(hand_output)

    print("FlightGear's position during the replay (lat, lon deg, alt m, off the track m):")
    off_track = [_distance_m(p, truth).min() for p in reported]
    for p, off in zip(reported, off_track):
        print(f"  {p[0]:.7f} {p[1]:.7f} {p[2]:8.2f} {off:7.2f}")
    assert len(reported) >= 5 and max(off_track) < ON_TRACK_M, off_track
    assert max(_distance_m(p, truth[:1]).min() for p in reported) > 1000.0, "it followed"

    assert hand.returncode == 0, hand_output
    settings = tables.read_json(hand_dir / "run.json")
    hand_truth = tables.read_csv(hand_dir / "truth.csv")
    start = hand_truth.iloc[:1]
    last = hand_truth.iloc[-1]
    run_m = _distance_m((last["lat_deg"], last["lon_deg"], last["alt_m"]), start)[0]
    print(
        f"hand-flown: {run_m:.1f} m down the runway at {last['vc_mps']:.1f} m/s; FlightGear "
        f"showed the aircraft {_distance_m(rolled, start)[0]:.1f} m from the threshold; "
        f"end {settings['end']}"
    )
    assert settings["pilot"] == "fgfs" and settings["end"]["reason"] == "duration", settings
    assert run_m > 100.0 and last["vc_mps"] > 15.0
    assert _distance_m(rolled, start)[0] > 100.0, "FlightGear showed the roll"

    image = read_xwd(shot)
    png = tmp_path / "flightgear.png"
    matplotlib.image.imsave(png, image)
    if os.environ.get("INS_SIM_SCREENSHOT"):
        shutil.copyfile(png, os.environ["INS_SIM_SCREENSHOT"])
    assert image.shape == (HEIGHT, WIDTH, 3) and image.std() > 10.0, "a picture, not a blank"
