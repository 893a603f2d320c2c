"""The kinds of phase a scenario flies: one class each, owning its keys, its targets, its
expected length and its control law.

A phase is a frozen dataclass of its ``name`` and its keys (every key carries its unit); the
class attribute ``kind`` is its name in a scenario file, and KINDS, the one list of kinds,
maps that name to the class. ``begin`` starts the phase on the pilot (flight.pilot.Pilot):
it sets what the pilot holds (height, heading, throttle) and returns the phase's control law
for this flight, a Law that flies one sample at a time through the pilot's shared loops and
says when the phase is done. A new kind is a new class and its entry in KINDS.
"""

import math
import re
from abc import ABC, abstractmethod
from dataclasses import dataclass, fields
from typing import ClassVar

from ins_sim.constants import STANDARD_GRAVITY_MPS2
from ins_sim.flight.jsbsim_fdm import FIELD
from ins_sim.flight.pilot import FlightError
from ins_sim.flight.timeline import INITIAL_CLIMB_MPS, ROLL_ACCEL_MPS2, ROLL_IN_S
from ins_sim.nav.attitude import wrap_rad

THETA, GAMMA, PITCH_RATE = FIELD["theta_rad"], FIELD["gamma_rad"], FIELD["rate_z1_radps"]
ALT, VC, AGL = FIELD["alt_m"], FIELD["vc_mps"], FIELD["h_agl_m"]

PHASE_NAME = re.compile(r"[^,\"\r\n]+")
BANK_RANGE_DEG = (5.0, 15.0)
"""The manual's turns: 5-15 deg of bank."""
CLIMB_PITCH_RANGE_DEG = (2.0, 8.0)
"""The manual's climb: pitch held within 2-8 deg."""
DEFAULT_CLIMB_MPS = 8.0
ALT_TOLERANCE_M = 15.0
"""A climb has reached its height, and a level phase held it, within this distance."""
HEADING_TOLERANCE_DEG = 1.0
"""A turn has reached its heading within this angle."""
HEADING_TOLERANCE_RAD = math.radians(HEADING_TOLERANCE_DEG)
HOLD_BANK_RAD = math.radians(5.0)
"""Largest bank the heading-hold commands outside turns."""
ROLLED_OUT_RAD = math.radians(2.0)
"""A turn is over when the heading is reached and the bank is below this."""
ROTATION_HANDOVER_RAD = math.radians(3.0)
"""The rotation's fixed nose-up elevator gives way to the pitch loop this far below the
lift-off pitch."""


@dataclass(frozen=True, kw_only=True)
class Phase(ABC):
    """One phase of a flight: its ``name`` (a column of truth.csv) and the keys of its kind.

    Every kind has ``max_s``: the phase fails if its target is not reached within that many
    seconds (None: the phase has no target it could miss).
    """

    kind: ClassVar[str]
    """The kind's name in a scenario file."""
    name: str

    @classmethod
    def from_section(cls, s, aircraft, elevation_m):
        """The phase of a scenario's ``phases[k]`` (a files.yaml_keys.Section whose ``kind``
        is read), its keys checked against ``aircraft`` and the runway's height above the
        ellipsoid ``elevation_m`` (m); a key left out, or null, takes the field's default.
        InputError names the first key that is missing, unknown or out of range."""
        name = s.text("name")
        if not PHASE_NAME.fullmatch(name):
            s.fail(
                "name",
                f"{name!r}: expected a phase name without commas, quotes or line breaks "
                "(it is a column of truth.csv)",
            )
        keys = cls._keys(s, aircraft, elevation_m)
        s.done()
        return cls(name=name, **{key: value for key, value in keys.items() if value is not None})

    @classmethod
    @abstractmethod
    def _keys(cls, s, aircraft, elevation_m):
        """{key: value} read from Section ``s`` in the order of the fields (the first bad key
        is the one reported); None for an optional key left out."""

    def targets(self):
        """run.json's ``targets`` (docs/formats.md): the keys that are set, in field order."""
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if f.name != "name" and getattr(self, f.name) is not None
        }

    @abstractmethod
    def estimate_s(self, aircraft, height_m, heading_deg):
        """Expected length of the phase (s), begun at ``height_m`` (ellipsoidal, m) on the
        aviation heading ``heading_deg``, for fly's progress bar (flight.timeline)."""

    def height_after_m(self, height_m):
        """Expected height at the phase's end (ellipsoidal, m), from that at its start."""
        return height_m

    def heading_after_deg(self, heading_deg):
        """Expected aviation heading at the phase's end (deg), from that at its start."""
        return heading_deg

    @abstractmethod
    def begin(self, pilot, s, t_s):
        """Start the phase on ``pilot`` (flight.pilot.Pilot, whose loops are handed over) at
        state ``s`` and time t_s (s); returns its Law for this flight."""


class Law:
    """A phase's control law for one flight, from its begin: ``step(s, t_s)`` commands one
    sample from the state ``s`` (jsbsim_fdm.FIELDS order, SI) at time t_s (s) and returns True
    when the phase is done; ``progress(s)``, for a phase with ``max_s``, says how far it got
    (the message of a target not reached)."""

    def __init__(self, phase, pilot):
        self.phase = phase
        self.pilot = pilot


def _max_s(s):
    return s.number("max_s", "s", low=1.0)


def _throttle(s):
    return s.number("throttle", "fraction of full thrust", low=0.0, high=1.0)


def _climb_pitch_deg(s, key, **default):
    return s.number(
        key,
        "deg",
        **default,
        low=CLIMB_PITCH_RANGE_DEG[0],
        high=CLIMB_PITCH_RANGE_DEG[1],
        why=" (the manual's climb)",
    )


def _alt_m(s, aircraft, elevation_m, **default):
    return s.number(
        "alt_m",
        "m",
        **default,
        low=elevation_m + 100.0,
        high=aircraft.ceiling_m,
        why=f" (100 m above the runway to the {aircraft.name}'s ceiling)",
    )


def _speed_mps(s, aircraft):
    return s.number(
        "speed_mps",
        "m/s",
        default=None,
        low=aircraft.min_speed_mps,
        high=300.0,
        why=f" (the {aircraft.name}'s envelope)",
    )


def _bank_deg(s):
    return s.number(
        "bank_deg",
        "deg",
        low=BANK_RANGE_DEG[0],
        high=BANK_RANGE_DEG[1],
        why=" (the manual's turns)",
    )


def _airspeed_mps(phase, aircraft):
    """The airspeed a cruising phase holds (m/s): its ``speed_mps``, else the cruise speed."""
    return phase.speed_mps if phase.speed_mps is not None else aircraft.cruise_speed_mps


@dataclass(frozen=True, kw_only=True)
class Takeoff(Phase):
    """Brakes off at ``throttle`` (fraction of full thrust), rotate at the aircraft's speed to
    ``pitch_deg``; done ``until_agl_m`` above the runway."""

    kind = "takeoff"
    max_s: float
    throttle: float
    pitch_deg: float
    until_agl_m: float

    @classmethod
    def _keys(cls, s, aircraft, elevation_m):
        return {
            "max_s": _max_s(s),
            "throttle": _throttle(s),
            "pitch_deg": _climb_pitch_deg(s, "pitch_deg"),
            "until_agl_m": s.number("until_agl_m", "m", low=aircraft.gear_up_agl_m, high=1000.0),
        }

    def estimate_s(self, aircraft, height_m, heading_deg):
        """A roll at ROLL_ACCEL_MPS2 to the rotation speed, then INITIAL_CLIMB_MPS."""
        return aircraft.rotate_speed_mps / ROLL_ACCEL_MPS2 + self.until_agl_m / INITIAL_CLIMB_MPS

    def height_after_m(self, height_m):
        return height_m + self.until_agl_m

    def begin(self, pilot, s, t_s):
        pilot.alt_hold_m = None
        pilot.heading_hold_rad = pilot.heading_rad
        pilot.set_takeoff_configuration()
        pilot.set_throttle(self.throttle)
        return _TakeoffLaw(self, pilot)


class _TakeoffLaw(Law):
    """Ground run on the runway heading, a fixed nose-up elevator from the rotation speed
    (the manual's "+5 deg of elevator"), then the pitch loop to ``pitch_deg``."""

    def __init__(self, phase, pilot):
        super().__init__(phase, pilot)
        self.pitch_cmd_rad = math.radians(phase.pitch_deg)
        self.rotation_s = None
        """Time the rotation speed was reached (s; None before)."""
        self.rotated = False
        """The pitch loop has taken over from the fixed elevator."""

    def step(self, s, t_s):
        pilot = self.pilot
        ac = pilot.aircraft
        pitch_cmd = self.pitch_cmd_rad
        if self.rotation_s is None and s[VC] >= ac.rotate_speed_mps:
            self.rotation_s = t_s
        if (
            self.rotation_s is not None
            and not self.rotated
            and s[THETA] >= pitch_cmd - ROTATION_HANDOVER_RAD
        ):
            self.rotated = True
            pilot.hand_over_pitch(s, pitch_cmd, ac.rotation_elevator)
        if self.rotated:
            pilot.attitude(s, pitch_cmd, pilot.bank_for_heading(HOLD_BANK_RAD))
        else:
            elevator = 0.0 if self.rotation_s is None else ac.rotation_elevator
            pilot.fdm.controls(elevator, 0.0, pilot.rudder(s))
        return pilot.airborne and s[AGL] >= self.phase.until_agl_m

    def progress(self, s):
        return (
            f"height {s[AGL]:.1f} m above the runway of {self.phase.until_agl_m:g} m, "
            f"airspeed {s[VC]:.1f} m/s"
        )


@dataclass(frozen=True, kw_only=True)
class Climb(Phase):
    """Fixed ``throttle``, vertical speed up to ``climb_mps`` by pitch within
    [pitch_min_deg, pitch_max_deg]; done within ALT_TOLERANCE_M of ``alt_m`` (ellipsoidal)."""

    kind = "climb"
    max_s: float
    throttle: float
    alt_m: float
    climb_mps: float = DEFAULT_CLIMB_MPS
    pitch_min_deg: float = CLIMB_PITCH_RANGE_DEG[0]
    pitch_max_deg: float = CLIMB_PITCH_RANGE_DEG[1]

    @classmethod
    def from_section(cls, s, aircraft, elevation_m):
        phase = super().from_section(s, aircraft, elevation_m)
        if phase.pitch_min_deg > phase.pitch_max_deg:
            s.fail(
                "pitch_min_deg",
                f"{phase.pitch_min_deg:g} deg is above pitch_max_deg {phase.pitch_max_deg:g} deg",
            )
        return phase

    @classmethod
    def _keys(cls, s, aircraft, elevation_m):
        return {
            "max_s": _max_s(s),
            "throttle": _throttle(s),
            "alt_m": _alt_m(s, aircraft, elevation_m),
            "climb_mps": s.number("climb_mps", "m/s", default=None, low=1.0, high=25.0),
            "pitch_min_deg": _climb_pitch_deg(s, "pitch_min_deg", default=None),
            "pitch_max_deg": _climb_pitch_deg(s, "pitch_max_deg", default=None),
        }

    def estimate_s(self, aircraft, height_m, heading_deg):
        """The height to climb over ``climb_mps``."""
        return abs(self.alt_m - height_m) / self.climb_mps

    def height_after_m(self, height_m):
        return self.alt_m

    def begin(self, pilot, s, t_s):
        pilot.alt_hold_m = self.alt_m
        pilot.set_throttle(self.throttle)
        return _ClimbLaw(self, pilot)


class _ClimbLaw(Law):
    def __init__(self, phase, pilot):
        super().__init__(phase, pilot)
        self.pitch_range_rad = (
            math.radians(phase.pitch_min_deg),
            math.radians(phase.pitch_max_deg),
        )

    def step(self, s, t_s):
        phase, pilot = self.phase, self.pilot
        pitch = pilot.pitch_for_height(s, phase.alt_m, phase.climb_mps, *self.pitch_range_rad)
        pilot.attitude(s, pitch, pilot.bank_for_heading(HOLD_BANK_RAD))
        return abs(s[ALT] - phase.alt_m) < ALT_TOLERANCE_M

    def progress(self, s):
        return f"height {s[ALT]:.1f} m of {self.phase.alt_m:g} m"


@dataclass(frozen=True, kw_only=True)
class Level(Phase):
    """Hold ``alt_m`` (default: the height already held, else the one at its start) and
    ``speed_mps`` (default: the aircraft's cruise speed) for ``duration_s``; fails if the
    height is not held within ALT_TOLERANCE_M at its end."""

    kind = "level"
    max_s: ClassVar[None] = None
    """No time limit: a level phase ends after duration_s (failing if the height is off)."""
    alt_m: float | None = None
    duration_s: float
    speed_mps: float | None = None

    @classmethod
    def _keys(cls, s, aircraft, elevation_m):
        return {
            "alt_m": _alt_m(s, aircraft, elevation_m, default=None),
            "duration_s": s.number("duration_s", "s", low=0.0),
            "speed_mps": _speed_mps(s, aircraft),
        }

    def estimate_s(self, aircraft, height_m, heading_deg):
        """``duration_s``."""
        return self.duration_s

    def begin(self, pilot, s, t_s):
        pilot.hold_height(s, self.alt_m)
        return _LevelLaw(self, pilot, t_s)


class _LevelLaw(Law):
    def __init__(self, phase, pilot, t_s):
        super().__init__(phase, pilot)
        self.start_s = t_s
        self.speed_mps = _airspeed_mps(phase, pilot.aircraft)

    def step(self, s, t_s):
        pilot = self.pilot
        pilot.cruise(s, HOLD_BANK_RAD, self.speed_mps)
        if t_s - self.start_s < self.phase.duration_s:
            return False
        if abs(s[ALT] - pilot.alt_hold_m) > ALT_TOLERANCE_M:
            raise FlightError(
                self.phase.name,
                t_s,
                f"height {s[ALT]:.1f} m not held within {ALT_TOLERANCE_M:g} m "
                f"of {pilot.alt_hold_m:.1f} m",
            )
        return True


def _turn_s(phase, aircraft, angle_deg):
    """The angle over the rate of a coordinated turn, g tan(bank) / V (V: the phase's
    airspeed), plus ROLL_IN_S."""
    rate_radps = (
        STANDARD_GRAVITY_MPS2
        * math.tan(math.radians(phase.bank_deg))
        / _airspeed_mps(phase, aircraft)
    )
    return math.radians(abs(angle_deg)) / rate_radps + ROLL_IN_S


@dataclass(frozen=True, kw_only=True)
class Turn(Phase):
    """A coordinated turn of ``turn_deg`` (positive to the right) at ``bank_deg``, holding the
    height and ``speed_mps`` (default: the aircraft's cruise speed)."""

    kind = "turn"
    max_s: float
    speed_mps: float | None = None
    turn_deg: float
    bank_deg: float

    @classmethod
    def from_section(cls, s, aircraft, elevation_m):
        phase = super().from_section(s, aircraft, elevation_m)
        if phase.turn_deg == 0.0:
            s.fail(
                "turn_deg",
                "a turn of 0 deg has no target; expected a nonzero angle (positive to the right)",
            )
        return phase

    @classmethod
    def _keys(cls, s, aircraft, elevation_m):
        return {
            "max_s": _max_s(s),
            "speed_mps": _speed_mps(s, aircraft),
            "turn_deg": s.number("turn_deg", "deg", low=-3600.0, high=3600.0),
            "bank_deg": _bank_deg(s),
        }

    def estimate_s(self, aircraft, height_m, heading_deg):
        """``turn_deg`` at the rate of a coordinated turn (_turn_s)."""
        return _turn_s(self, aircraft, self.turn_deg)

    def heading_after_deg(self, heading_deg):
        return (heading_deg + self.turn_deg) % 360.0

    def begin(self, pilot, s, t_s):
        pilot.hold_height(s)
        pilot.heading_hold_rad = pilot.heading_rad + math.radians(self.turn_deg)
        return _TurnLaw(self, pilot)


@dataclass(frozen=True, kw_only=True)
class Heading(Phase):
    """A turn the shorter way to the aviation heading ``heading_deg`` at ``bank_deg``, holding
    the height and ``speed_mps`` (default: the aircraft's cruise speed)."""

    kind = "heading"
    max_s: float
    speed_mps: float | None = None
    heading_deg: float
    bank_deg: float

    @classmethod
    def _keys(cls, s, aircraft, elevation_m):
        return {
            "max_s": _max_s(s),
            "speed_mps": _speed_mps(s, aircraft),
            "heading_deg": s.number("heading_deg", "deg", low=0.0, high=360.0),
            "bank_deg": _bank_deg(s),
        }

    def estimate_s(self, aircraft, height_m, heading_deg):
        """The shorter angle to ``heading_deg`` at the rate of a coordinated turn (_turn_s)."""
        return _turn_s(self, aircraft, (self.heading_deg - heading_deg + 180.0) % 360.0 - 180.0)

    def heading_after_deg(self, heading_deg):
        return self.heading_deg

    def begin(self, pilot, s, t_s):
        pilot.hold_height(s)
        pilot.heading_hold_rad = pilot.heading_rad + wrap_rad(
            math.radians(self.heading_deg) - pilot.heading_rad
        )
        return _TurnLaw(self, pilot)


class _TurnLaw(Law):
    """A turn or a heading change: cruise at up to ``bank_deg`` toward the held heading; done
    within HEADING_TOLERANCE_DEG of it with the bank below ROLLED_OUT_RAD."""

    def __init__(self, phase, pilot):
        super().__init__(phase, pilot)
        self.bank_rad = math.radians(phase.bank_deg)
        self.speed_mps = _airspeed_mps(phase, pilot.aircraft)

    def step(self, s, t_s):
        pilot = self.pilot
        pilot.cruise(s, self.bank_rad, self.speed_mps)
        return (
            abs(pilot.heading_hold_rad - pilot.heading_rad) < HEADING_TOLERANCE_RAD
            and abs(s[GAMMA]) < ROLLED_OUT_RAD
        )

    def progress(self, s):
        short_deg = math.degrees(self.pilot.heading_hold_rad - self.pilot.heading_rad)
        return f"heading {short_deg:.1f} deg short of the target"


KINDS = {cls.kind: cls for cls in (Takeoff, Climb, Level, Turn, Heading)}
"""Each kind of phase by its name in a scenario file, in the order error messages list them."""
