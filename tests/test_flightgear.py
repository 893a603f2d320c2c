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
import threading
import time
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
from fake_flightgear import free_port_pair
from flights import SCENARIOS, flown

from ins_sim.files import tables
from ins_sim.flight.scenario import load_scenario
from ins_sim.live import link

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
    pytest.mark.xdist_group("bikf-circuit"),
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
SESSIONS = int(os.environ.get("INS_SIM_FLIGHTGEAR_SESSIONS", "1"))
"""How many 10-minute hand flights ``test_hand_flights_survive`` flies one after another
(``make test-flightgear SESSIONS=10`` for the issue's count)."""
AS_BEFORE = os.environ.get("INS_SIM_FLIGHTGEAR_BEFORE") == "1"
"""Fly the sessions as before: fgfs started as ``fly`` printed it before its hint (shader
effects on), and a fall of fgfs ends the session (before the pause, the flight ended when
FlightGear was silent for 10 s)."""
SESSION_S = 600.0
"""A session: the scenario's 180 s of alignment and 420 s of flight, at real time."""
LATE_S = 900.0
"""A session not over this long after its end is lost (FlightGear never came back)."""
HUNG_S = 120.0
"""fgfs that has not answered its property server this long has hung (seen here: a frame of
llvmpipe's that never ends, a rasteriser thread busy in its generated code for minutes): the
person restarts it, as the paused flight asks."""
PITCH_DEG = 6.0
"""The hand holds this pitch in the climb."""
ON_TRACK_M = 15.0
"""FlightGear reports the position of the last packet it has read: within one packet of the
track's rows at 10x (0.17 s of flight, 8.5 m at 50 m/s) plus its frame's lag."""
WIDTH, HEIGHT = 1024, 768
NO_GPU_FLAGS = (
    "--texture-filtering=1",
    "--prop:/sim/rendering/shader-effects=false",
    "--prop:/sim/rendering/shaders/quality-level=0",
)
"""Without a graphics card Mesa's llvmpipe crashes fgfs (SIGSEGV in free() under
llvm::VectorType::get, Mesa 22.3 with LLVM 15) within one to three minutes, packets or none,
while it builds the fragment code of FlightGear's default 8x anisotropic texture filtering;
with filtering 1 it runs (docs/flightgear.md), faster still without shader effects."""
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


HINT_FLAGS = tuple(w.rstrip(":,") for w in link.NO_GPU_HINT.split() if w.startswith("--"))
"""The flags of the hint ``fly`` prints under the fgfs command line, as a student adds them."""


def _fgfs_words(port, telnet, shaders=False, geometry=True):
    """The fgfs command line: the one ``fly --pilot fgfs`` prints (link.fgfs_command) with
    NO_GPU_FLAGS and a WIDTH x HEIGHT window, made headless and light (docs/flightgear.md), with
    its property server on ``telnet``; without ``geometry`` the printed hint's flags instead
    of NO_GPU_FLAGS and the window (a student's start), and with ``shaders`` neither (fgfs as
    ``fly`` printed it before the hint)."""
    if shaders:
        options = ()
    elif geometry:
        options = (f"--geometry={WIDTH}x{HEIGHT}", *NO_GPU_FLAGS)
    else:
        options = HINT_FLAGS
    return [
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
        *options,
        *LIGHT_SCENERY,
    ]


def _start_fgfs(env, port, telnet, log, shaders=False, geometry=True):
    """fgfs started (a session leader, its output appended to ``log``)."""
    return subprocess.Popen(
        _fgfs_words(port, telnet, shaders, geometry),
        env=env,
        stdout=log.open("a"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )


def _wait_listening(fgfs, telnet, log, deadline):
    """Until fgfs's property server listens (it answers later: PropertyServer.get)."""
    while True:
        assert fgfs.poll() is None, f"fgfs exited ({fgfs.returncode}); see {log}"
        try:
            with socket.create_connection(("127.0.0.1", telnet), timeout=1.0):
                return
        except OSError:
            assert time.monotonic() < deadline, f"fgfs never listened; see {log}"
            time.sleep(0.5)


def _start_xvfb(display):
    return subprocess.Popen(
        ["Xvfb", display, "-screen", "0", f"{WIDTH}x{HEIGHT}x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )


@pytest.fixture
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
    xvfb = _start_xvfb(display)
    log = tmp / "fgfs.log"
    fgfs = replay = None
    try:
        time.sleep(1.0)
        fgfs = _start_fgfs(env, port, telnet, log)
        deadline = time.monotonic() + ANSWER_S
        _wait_listening(fgfs, telnet, log, deadline)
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


class Hand:
    """The person at FlightGear's controls, through its property server once a second: brakes
    off and full throttle once the alignment is over (again after each restart of fgfs, which
    starts with its parking brake set and its throttle closed), then wings held level and the
    pitch near PITCH_DEG with aileron and elevator, from the attitude FlightGear shows."""

    def __init__(self):
        self.server = None
        self.released = False

    def connect(self, telnet):
        """Reconnect to a (re)started fgfs's property server; False while it does not answer."""
        server = None
        try:
            server = PropertyServer(telnet, timeout_s=5.0)
            server.get("/sim/time/elapsed-sec")
        except OSError:
            if server is not None:
                server.close()
            return False
        self.close()
        self.server, self.released = server, False
        return True

    def fly(self, alignment_over):
        """One look at the instruments and, once the alignment is over, one move of the stick;
        False if fgfs did not answer."""
        if self.server is None:
            return False
        try:
            if not alignment_over:
                self.server.get("/sim/time/elapsed-sec")
                return True
            if not self.released:
                for prop, value in C172P_TAKEOFF:
                    self.server.set(prop, value)
                self.released = True
            attitude = self.server.ls("/orientation")
            roll_deg, pitch_deg = float(attitude["roll-deg"]), float(attitude["pitch-deg"])
            aileron = np.clip(-0.02 * roll_deg, -0.2, 0.2)
            elevator = np.clip(-0.1 + 0.01 * (pitch_deg - PITCH_DEG), -0.3, 0.1)
            self.server.set("/controls/flight/aileron", f"{aileron:.3f}")
            self.server.set("/controls/flight/elevator", f"{elevator:.3f}")
        except OSError:
            return False
        return True

    def close(self):
        if self.server is not None:
            self.server.close()
            self.server = None


def _lines_of(process):
    """The lines ``process`` prints, gathered by a thread as they come."""
    lines = []

    def gather():
        for line in process.stdout:
            lines.append(line.rstrip("\n"))

    threading.Thread(target=gather, daemon=True).start()
    return lines


def _session(tmp, n):
    """One hand flight of SESSION_S at real time from a fresh fgfs started as a student starts
    it (the printed command and hint), restarted whenever it falls or hangs (unless
    AS_BEFORE: the command as printed before the hint, and a fall ends it); {falls,
    pauses, end, problem, t_s, liftoff_s, wall_s, said}, falls as (wall s, "crashed" or
    "hung"), liftoff_s the run's first lift-off (None: the aircraft never flew)."""
    display, port, telnet = _free_display(), free_port_pair(), free_port_pair()
    env = dict(os.environ, DISPLAY=display, HOME=str(HOME))
    (HOME / ".fgfs" / "fgfs_lock.pid").unlink(missing_ok=True)
    log = tmp / f"fgfs-{n}.log"
    run_dir = tmp / f"hand-{n}"
    xvfb = _start_xvfb(display)
    fgfs = hand = None
    pilot = Hand()
    falls, said = [], []
    start_s = time.monotonic()
    try:
        time.sleep(1.0)
        fgfs = _start_fgfs(env, port, telnet, log, shaders=AS_BEFORE, geometry=False)
        answered_s = None
        _wait_listening(fgfs, telnet, log, start_s + ANSWER_S)
        after_alignment_s = SESSION_S - load_scenario(BIKF).align_s
        hand = _ins_sim(
            "fly", str(BIKF), "--pilot", "fgfs", "--fgfs", str(port),
            "--duration-s", f"{after_alignment_s:g}", "--out", str(run_dir),
        )  # fmt: skip
        said = _lines_of(hand)
        started_s = time.monotonic()
        while hand.poll() is None:
            now_s = time.monotonic()
            silent_s = now_s - (answered_s or started_s)
            hung = silent_s > (HUNG_S if answered_s else ANSWER_S)
            if fgfs.poll() is not None or hung:
                falls.append((round(now_s - start_s), "hung" if fgfs.poll() is None else "crashed"))
                pilot.close()
                _end_group(fgfs)
                if AS_BEFORE:
                    hand.send_signal(signal.SIGTERM)  # the flight ended here before the pause
                    break
                (HOME / ".fgfs" / "fgfs_lock.pid").unlink(missing_ok=True)
                fgfs = _start_fgfs(env, port, telnet, log, geometry=False)
                started_s, answered_s = time.monotonic(), None
            elif now_s - start_s > SESSION_S + LATE_S:
                hand.send_signal(signal.SIGTERM)
                break
            elif pilot.server is not None or pilot.connect(telnet):
                if pilot.fly(any("alignment over" in line for line in said)):
                    answered_s = time.monotonic()
                else:
                    pilot.close()
            time.sleep(1.0)
        hand.wait(60)
    finally:
        pilot.close()
        if hand is not None and hand.poll() is None:
            hand.kill()
        for process in (fgfs, xvfb):
            if process is not None:
                _end_group(process)
        (tmp / f"fly-{n}.txt").write_text("\n".join(said) + "\n")
    settings = tables.read_json(run_dir / "run.json") if (run_dir / "run.json").exists() else {}
    end = settings.get("end", {})
    return {
        "falls": falls,
        "pauses": sum("the flight is paused" in line for line in said),
        "end": end.get("reason", "nothing written"),
        "problem": end.get("problem", ""),
        "t_s": end.get("t_s", 0.0),
        "liftoff_s": (settings.get("liftoff") or {}).get("t_s"),
        "wall_s": time.monotonic() - start_s,
        "said": said,
    }


def test_hand_flights_survive_ten_minutes(tmp_path):
    """SESSIONS hand flights of 10 minutes, each from a fresh fgfs, one after another: each
    must end at its duration, its whole 600 s flown (fgfs restarted whenever it falls, as the
    paused flight asks) with the aircraft off the ground, unless AS_BEFORE, which counts how
    many survive as before."""
    flown("bikf-circuit")  # the scenario's settling compiled before the first fgfs
    HOME.mkdir(parents=True, exist_ok=True)
    sessions = []
    for n in range(SESSIONS):
        sessions.append(_session(tmp_path, n))
        s = sessions[-1]
        print(f"session {n}: {s['end']} at {s['t_s']:.1f} s, lift-off {s['liftoff_s']}, "
              f"{s['wall_s']:.0f} s of wall time, {s['pauses']} pauses, fgfs fell {s['falls']}",
              flush=True)  # fmt: skip
    print(f"\n{'before' if AS_BEFORE else 'now'}: {SESSIONS} hand flights of {SESSION_S:g} s")
    print(" n  end       flown_s  liftoff_s  wall_s  pauses  fgfs fell (s of wall time, how)")
    for n, s in enumerate(sessions):
        liftoff = "-" if s["liftoff_s"] is None else f"{s['liftoff_s']:.1f}"
        print(
            f"{n:2d}  {s['end']:8s}  {s['t_s']:7.1f}  {liftoff:>9s}  {s['wall_s']:6.0f}  "
            f"{s['pauses']:6d}  {s['falls'] or '-'}"
        )
    survived = [
        s["end"] == "duration" and s["t_s"] >= SESSION_S - 1.0 and s["liftoff_s"] is not None
        for s in sessions
    ]
    print(f"survived: {sum(survived)} of {SESSIONS}")
    if not AS_BEFORE:
        lost = [(n, s["end"], s["problem"], s["said"][-5:]) for n, s in enumerate(sessions)]
        assert all(survived), [loss for loss, ok in zip(lost, survived) if not ok]
