"""The link to FlightGear: the address of ``--fgfs [HOST:]PORT``, the two UDP sockets, and
the ``fgfs`` command line that makes FlightGear listen and answer on them.

FlightGear reads FGNetFDM packets on HOST:PORT (its ``--native-fdm`` input) and, when the
person flies from its cockpit, sends its FGNetCtrls packets to PORT + 1 on this machine.
Without HOST FlightGear runs here and everything stays on 127.0.0.1; with a HOST, ins_sim
listens only on its own address toward HOST, never on every interface.
"""

import errno
import ipaddress
import shlex
import socket
from dataclasses import dataclass

from ins_sim.exceptions import InputError, Parameter
from ins_sim.live import native

FGFS = Parameter("fgfs")
"""The parameter an address of FlightGear comes from, for messages."""
LOCALHOST = "127.0.0.1"
FGFS_INPUT_HZ = 60
"""How often FlightGear reads its FDM socket (``--native-fdm=socket,in,HZ,...``); it takes
every packet waiting at each read, so this need only reach the packet rate."""
FGFS_CONTROLS_HZ = 50
"""How often FlightGear sends its controls (``--native-ctrls=socket,out,HZ,...``)."""


@dataclass(frozen=True)
class Address:
    """Where FlightGear listens: its IPv4 address ``host`` and FDM ``port``; its controls come
    back to ``port + 1`` on ``local``, this machine's address toward it."""

    host: str
    port: int
    local: str

    @property
    def controls_port(self):
        """The UDP port FlightGear's controls arrive on."""
        return self.port + 1

    def __str__(self):
        return f"{self.host}:{self.port}"


def parse_address(text, where=FGFS):
    """The Address of ``[HOST:]PORT`` (InputError naming ``where`` if it is not one)."""
    host, sep, port_text = str(text).rpartition(":")
    if not sep:
        host = LOCALHOST
    if not port_text.isdigit() or not 1024 <= int(port_text) <= 65534:
        raise InputError(
            where,
            f"{text!r}: expected [HOST:]PORT with PORT from 1024 to 65534 (FlightGear's "
            "controls come back to PORT + 1)",
        )
    try:
        resolved = socket.getaddrinfo(host, None, socket.AF_INET, socket.SOCK_DGRAM)[0][4][0]
    except (OSError, UnicodeError) as exc:
        raise InputError(where, f"{host!r}: not a host this machine can reach ({exc})") from None
    return Address(resolved, int(port_text), _local_address(resolved, int(port_text), where))


def _local_address(host, port, where):
    """This machine's IPv4 address toward ``host`` (127.0.0.1 for a loopback host): the one a
    UDP socket connected to it sends from (connecting a UDP socket sends nothing)."""
    if ipaddress.ip_address(host).is_loopback:
        return LOCALHOST
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        probe.connect((host, port))
        return probe.getsockname()[0]
    except OSError as exc:
        raise InputError(where, f"{host}: no route to it from this machine ({exc})") from None
    finally:
        probe.close()


class FdmSender:
    """Sends FGNetFDM packets to FlightGear's address (UDP, from an ephemeral port)."""

    def __init__(self, address):
        self.address = address
        self.sent = 0
        self._socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def send(self, packet):
        """Send one packet; a failure (no route, a full buffer) is not raised: the flight
        goes on whether FlightGear is there or not. ``sent`` counts the packets sent."""
        try:
            self._socket.sendto(packet, (self.address.host, self.address.port))
            self.sent += 1
        except OSError:
            pass

    def close(self):
        self._socket.close()


class ControlsReceiver:
    """Listens for FlightGear's FGNetCtrls packets on the address's controls port."""

    def __init__(self, address, where=FGFS):
        self.address = address
        self.latest = None
        self.non_finite = 0
        self._socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self._socket.bind((address.local, address.controls_port))
        except OSError as exc:
            self._socket.close()
            busy = " (in use: another ins_sim?)" if exc.errno == errno.EADDRINUSE else ""
            raise InputError(
                where,
                f"cannot listen for FlightGear's controls on {address.local}:"
                f"{address.controls_port}{busy}: {exc.strerror or exc}",
            ) from None
        self._socket.setblocking(False)

    def poll(self):
        """Read every packet waiting; True if a valid one came. ``latest`` is the last one
        (native.NetControls); packets of another length or version are dropped, and so are
        those with a NaN or infinite field, counted in ``non_finite``."""
        got = False
        while True:
            try:
                packet = self._socket.recv(2 * native.CTRLS_BYTES)
            except (BlockingIOError, InterruptedError):
                return got
            try:
                self.latest = native.read_ctrls(packet)
            except native.NonFinitePacket:
                self.non_finite += 1
                continue
            except native.PacketError:
                continue
            got = True

    def close(self):
        self._socket.close()


def fgfs_command(aircraft, address, start=None, controls=False):
    """The ``fgfs`` command line (a list of words) that shows ``aircraft`` (FlightGear's
    name) driven by ins_sim at ``address``, placed at ``start`` (flight.scenario.Start) while
    it waits, and with ``controls`` sends the person's controls back."""
    words = [
        "fgfs",
        f"--aircraft={aircraft}",
        "--fdm=null",
        f"--native-fdm=socket,in,{FGFS_INPUT_HZ},{address.host},{address.port},udp",
    ]
    if controls:
        words.append(
            f"--native-ctrls=socket,out,{FGFS_CONTROLS_HZ},{address.local},"
            f"{address.controls_port},udp"
        )
    if start is not None:
        words += [
            f"--lat={start.lat_deg:.8f}",
            f"--lon={start.lon_deg:.8f}",
            f"--heading={start.heading_deg:g}",
        ]
    words.append("--timeofday=noon")
    return words


NO_GPU_HINT = (
    "(without a graphics card add --texture-filtering=1 --prop:/sim/rendering/shader-effects"
    "=false: software OpenGL crashes on FlightGear's 8x anisotropic texture filtering, and "
    "draws faster without shader effects)"
)
"""Printed under the command line (docs/flightgear.md, headless FlightGear)."""


def shown_command(words):
    """A command line as a shell would take it."""
    return " ".join(shlex.quote(w) for w in words)
