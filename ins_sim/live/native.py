"""FlightGear's native UDP packets, in network byte order (big-endian).

FGNetFDM version 24 (408 bytes) carries a flight model's state to FlightGear started with
``--fdm=null --native-fdm=socket,in,HZ,HOST,PORT,udp``; FGNetCtrls version 27 (744 bytes)
carries FlightGear's controls (keyboard, joystick, mouse) out with
``--native-ctrls=socket,out,HZ,HOST,PORT,udp``. Both are C structs of fixed-size fields laid
out with natural alignment, as FlightGear 2020.3 declares them (src/Network/net_fdm.hxx,
net_ctrls.hxx): a uint32 followed by a double leaves 4 bytes of padding. Field names are
FlightGear's; units are FlightGear's too (radians, metres for the position, feet per second
for the velocities, knots for the calibrated airspeed; docs/flightgear.md).
"""

import math
import struct
from dataclasses import dataclass

FDM_VERSION = 24
FDM_LAYOUT = (
    # (FlightGear's field name, struct code, count)
    ("version", "I", 1),
    ("padding", "I", 1),
    ("longitude", "d", 1),  # geodetic, rad
    ("latitude", "d", 1),  # geodetic, rad
    ("altitude", "d", 1),  # above sea level (FlightGear's ellipsoid), m
    ("agl", "f", 1),  # above ground, m; below -9000: FlightGear finds it from its scenery
    ("phi", "f", 1),  # roll, rad, right wing down positive
    ("theta", "f", 1),  # pitch, rad
    ("psi", "f", 1),  # true heading, rad, clockwise from North
    ("alpha", "f", 1),  # angle of attack, rad
    ("beta", "f", 1),  # sideslip, rad
    ("phidot", "f", 1),  # Euler rates, rad/s
    ("thetadot", "f", 1),
    ("psidot", "f", 1),
    ("vcas", "f", 1),  # calibrated airspeed, kt
    ("climb_rate", "f", 1),  # ft/s
    ("v_north", "f", 1),  # ft/s
    ("v_east", "f", 1),
    ("v_down", "f", 1),
    ("v_wind_body_north", "f", 1),  # relative to the air mass, ft/s
    ("v_wind_body_east", "f", 1),
    ("v_wind_body_down", "f", 1),
    ("A_X_pilot", "f", 1),  # specific force, body axes X nose, Y right, Z down, ft/s^2
    ("A_Y_pilot", "f", 1),
    ("A_Z_pilot", "f", 1),
    ("stall_warning", "f", 1),
    ("slip_deg", "f", 1),
    ("num_engines", "I", 1),
    ("eng_state", "I", 4),  # 0 off, 1 cranking, 2 running
    ("rpm", "f", 4),
    ("fuel_flow", "f", 4),
    ("fuel_px", "f", 4),
    ("egt", "f", 4),
    ("cht", "f", 4),
    ("mp_osi", "f", 4),
    ("tit", "f", 4),
    ("oil_temp", "f", 4),
    ("oil_px", "f", 4),
    ("num_tanks", "I", 1),
    ("fuel_quantity", "f", 4),
    ("num_wheels", "I", 1),
    ("wow", "I", 3),
    ("gear_pos", "f", 3),
    ("gear_steer", "f", 3),
    ("gear_compression", "f", 3),
    ("cur_time", "I", 1),
    ("warp", "i", 1),
    ("visibility", "f", 1),  # m
    ("elevator", "f", 1),  # control surface positions, normalised
    ("elevator_trim_tab", "f", 1),
    ("left_flap", "f", 1),
    ("right_flap", "f", 1),
    ("left_aileron", "f", 1),
    ("right_aileron", "f", 1),
    ("rudder", "f", 1),
    ("nose_wheel", "f", 1),
    ("speedbrake", "f", 1),
    ("spoilers", "f", 1),
)
"""FGNetFDM version 24, field by field (FlightGear's net_fdm.hxx)."""
FDM_STRUCT = struct.Struct(">" + "".join(f"{count}{code}" for _, code, count in FDM_LAYOUT))
FDM_BYTES = 408
NO_AGL_M = -9999.0
"""An ``agl`` below -9000 m tells FlightGear to take the height above its own ground."""

CTRLS_VERSION = 27
CTRLS_BYTES = 744
CTRLS_OFFSETS = {
    # FGNetCtrls version 27 (net_ctrls.hxx): byte offset and struct code of the fields read
    "version": (0, "I"),
    "aileron": (8, "d"),  # -1 .. 1, right wing down positive
    "elevator": (16, "d"),  # -1 .. 1, stick forward (nose down) positive
    "rudder": (24, "d"),  # -1 .. 1, right pedal positive
    "flaps": (56, "d"),  # 0 .. 1
    "num_engines": (88, "I"),
    "throttle": (160, "d"),  # throttle[0] of four doubles, 0 .. 1
    "brake_left": (496, "d"),  # 0 .. 1
    "brake_right": (504, "d"),
    "brake_parking": (528, "d"),
    "gear_handle": (536, "I"),  # 1: gear handle down
}
"""Where the controls ins_sim uses sit in an FGNetCtrls packet: after the uint32 version the
nine aero doubles start at 8; the four uint32 arrays of four after num_engines end at 156,
so the throttles start at 160 (alignment 8); brakes follow the fuel-management words at 496."""


class PacketError(ValueError):
    """A UDP packet that is not the expected FlightGear packet."""


class NonFinitePacket(PacketError):
    """An FGNetCtrls packet with a NaN or infinite field."""


def fdm_packet(values):
    """Bytes of one FGNetFDM version 24 packet.

    Parameters
    ----------
    values : dict
        FlightGear's field name (FDM_LAYOUT) -> a number, or a sequence for an array field
        (shorter sequences are padded with zeros); absent fields are zero. ``version`` is set.

    Returns
    -------
    bytes
        FDM_BYTES bytes, network byte order.
    """
    unknown = set(values) - {name for name, _, _ in FDM_LAYOUT}
    if unknown:
        raise KeyError(f"not FGNetFDM fields: {', '.join(sorted(unknown))}")
    flat = []
    for name, code, count in FDM_LAYOUT:
        value = FDM_VERSION if name == "version" else values.get(name, 0 if count == 1 else ())
        items = list(value) if count > 1 else [value]
        if len(items) > count:
            raise ValueError(f"FGNetFDM field {name} holds {count} values, not {len(items)}")
        items += [0] * (count - len(items))
        flat += [int(v) for v in items] if code in "Ii" else [float(v) for v in items]
    return FDM_STRUCT.pack(*flat)


@dataclass(frozen=True)
class NetControls:
    """The controls of one FGNetCtrls packet, in FlightGear's signs and ranges."""

    aileron: float
    elevator: float
    rudder: float
    flaps: float
    throttle: float
    brake_left: float
    brake_right: float
    brake_parking: float
    gear_down: bool


def read_ctrls(packet):
    """The controls (NetControls) of an FGNetCtrls version 27 packet; PacketError if the
    packet has another length or version, NonFinitePacket if a field is NaN or infinite (a
    NaN brake would release every brake: the packet is not used)."""
    if len(packet) != CTRLS_BYTES:
        raise PacketError(f"{len(packet)} bytes: expected an FGNetCtrls packet of {CTRLS_BYTES}")
    fields = {
        name: struct.unpack_from(">" + code, packet, offset)[0]
        for name, (offset, code) in CTRLS_OFFSETS.items()
    }
    if fields["version"] != CTRLS_VERSION:
        raise PacketError(
            f"FGNetCtrls version {fields['version']}: expected {CTRLS_VERSION} (FlightGear 2020.3)"
        )
    bad = [n for n, v in fields.items() if isinstance(v, float) and not math.isfinite(v)]
    if bad:
        raise NonFinitePacket(f"FGNetCtrls field {bad[0]} is {fields[bad[0]]!r}: not a control")
    return NetControls(
        aileron=fields["aileron"],
        elevator=fields["elevator"],
        rudder=fields["rudder"],
        flaps=fields["flaps"],
        throttle=fields["throttle"],
        brake_left=fields["brake_left"],
        brake_right=fields["brake_right"],
        brake_parking=fields["brake_parking"],
        gear_down=bool(fields["gear_handle"]),
    )
