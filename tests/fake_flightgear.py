"""A stand-in for FlightGear's two UDP ends on 127.0.0.1, written from FlightGear's published
packet layouts (src/Network/net_fdm.hxx version 24, net_ctrls.hxx version 27), not from the
project's encoder: it receives FGNetFDM packets as ``fgfs --native-fdm=socket,in,...`` would
and, as a cockpit, sends FGNetCtrls packets as ``--native-ctrls=socket,out,...`` would.
"""

import socket
import struct
import threading
import time

import numpy as np

FGNETFDM_V24 = np.dtype(
    [
        ("version", ">u4"),
        ("padding", ">u4"),
        ("longitude", ">f8"),
        ("latitude", ">f8"),
        ("altitude", ">f8"),
    ]
    + [
        (name, ">f4")
        for name in (
            "agl phi theta psi alpha beta phidot thetadot psidot vcas climb_rate v_north "
            "v_east v_down v_wind_body_north v_wind_body_east v_wind_body_down A_X_pilot "
            "A_Y_pilot A_Z_pilot stall_warning slip_deg"
        ).split()
    ]
    + [("num_engines", ">u4"), ("eng_state", ">u4", 4)]
    + [
        (name, ">f4", 4)
        for name in "rpm fuel_flow fuel_px egt cht mp_osi tit oil_temp oil_px".split()
    ]
    + [("num_tanks", ">u4"), ("fuel_quantity", ">f4", 4), ("num_wheels", ">u4")]
    + [("wow", ">u4", 3), ("gear_pos", ">f4", 3), ("gear_steer", ">f4", 3)]
    + [("gear_compression", ">f4", 3), ("cur_time", ">u4"), ("warp", ">i4")]
    + [("visibility", ">f4")]
    + [
        (name, ">f4")
        for name in (
            "elevator elevator_trim_tab left_flap right_flap left_aileron right_aileron "
            "rudder nose_wheel speedbrake spoilers"
        ).split()
    ]
)
"""FGNetFDM version 24 as numpy reads it: the fields in the header's order; the one padding
word after ``version`` is explicit, every later field falls on its natural alignment."""
assert FGNETFDM_V24.itemsize == 408


def ctrls_packet(aileron=0.0, elevator=0.0, rudder=0.0, flaps=0.0, throttle=0.0, brakes=0.0):
    """An FGNetCtrls version 27 packet (744 bytes): offsets from net_ctrls.hxx with C's
    natural alignment (doubles on 8 bytes): the aero doubles from 8, num_engines at 88, the
    throttles at 160, brakes left/right at 496/504, parking brake at 528, gear handle 536."""
    packet = bytearray(744)
    struct.pack_into(">I", packet, 0, 27)
    for offset, value in ((8, aileron), (16, elevator), (24, rudder), (56, flaps)):
        struct.pack_into(">d", packet, offset, value)
    struct.pack_into(">I", packet, 88, 1)
    struct.pack_into(">d", packet, 160, throttle)
    for offset in (496, 504, 528):
        struct.pack_into(">d", packet, offset, brakes)
    struct.pack_into(">I", packet, 536, 1)
    return bytes(packet)


def free_port_pair():
    """A UDP port p on 127.0.0.1 with p + 1 free too (FDM in, controls back)."""
    for _ in range(50):
        probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
        other = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            if port < 65535:
                other.bind(("127.0.0.1", port + 1))
                return port
        except OSError:
            pass
        finally:
            probe.close()
            other.close()
    raise RuntimeError("no pair of free UDP ports")


class FakeFlightGear:
    """Receives FGNetFDM packets on 127.0.0.1:port in a thread, keeping (arrival time, packet);
    with ``controls`` (an FGNetCtrls packet) it sends it to port + 1 every ``every_s`` until
    ``controls_for_s`` has passed since start (None: until stopped)."""

    def __init__(self, port, controls=None, every_s=0.02, controls_for_s=None):
        self.port = port
        self.controls = controls
        self.every_s = every_s
        self.controls_for_s = controls_for_s
        self.received = []
        self.sent = 0
        self._stop = threading.Event()
        self._rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
        self._rx.bind(("127.0.0.1", port))
        self._rx.settimeout(0.005)
        self._tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join(5)
        self._rx.close()
        self._tx.close()

    def _run(self):
        t0 = time.perf_counter()
        next_send = t0
        while not self._stop.is_set():
            now = time.perf_counter()
            sending = self.controls is not None and (
                self.controls_for_s is None or now - t0 < self.controls_for_s
            )
            if sending and now >= next_send:
                self._tx.sendto(self.controls, ("127.0.0.1", self.port + 1))
                self.sent += 1
                next_send = now + self.every_s
            try:
                packet = self._rx.recv(4096)
            except TimeoutError:
                continue
            self.received.append((time.perf_counter(), packet))

    def packets(self):
        """(arrival times (n,), decoded packets (n,) of FGNETFDM_V24); every packet must be
        408 bytes long."""
        sizes = {len(p) for _, p in self.received}
        assert sizes == {FGNETFDM_V24.itemsize}, f"packet sizes {sizes}"
        times = np.array([t for t, _ in self.received])
        decoded = np.frombuffer(b"".join(p for _, p in self.received), dtype=FGNETFDM_V24)
        return times, decoded
