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
V_ENU = (FIELD["v_east_mps"], FIELD["v_north_mps"], FIELD["v_up_mps"])

PHASE_NAME = re.compile(r"[^,\"\r\n]+")
BANK_RANGE_DEG = (5.0, 15.0)
"""The manual's turns: 5-15 deg of bank."""
CLIMB_PITCH_RANGE_DEG = (2.0, 8.0)
"""The manual's climb: pitch held within 2-8 deg."""
DEFAULT_CLIMB_MPS = 8.0
MIN_CLIMB_MPS = 1.0
"""The least vertical speed a climb commands below its height: a climb never descends."""
SPEED_TAU_S = 20.0
"""A climb brings its airspeed back to the one it began at with this time constant (s)."""
ENERGY_FILTER_S = 2.0
"""Time constant of the low-pass on the measured rate of specific energy (s)."""
CLIMB_EASE_MPS2 = 1.0
"""The vertical speed a climb commands moves toward its target by at most this many m/s
each second: the nose comes down from the take-off's climb without the pitch loop
overshooting below the manual's 2 deg (a chosen limit, 0.1 g)."""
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

    def note(self, aircraft):
        """A line saying what of this phase ``aircraft`` cannot do as asked (None: it can);
        load_scenario collects them and ``fly`` prints them."""
        return None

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


def _throttle_for(aircraft, climb_mps):
    """The throttle at which ``aircraft`` sustains the vertical speed ``climb_mps`` (m/s),
    from Aircraft.climb_rate_mps."""
    return aircraft.level_throttle + climb_mps / aircraft.climb_mps_per_throttle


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
        rate_mps = aircraft.climb_rate_mps(phase.throttle)
        if rate_mps < MIN_CLIMB_MPS:
            s.fail(
                "throttle",
                f"{phase.throttle:g}: the {aircraft.name} climbs at {rate_mps:.1f} m/s at this "
                f"thrust ({aircraft.path.name}: level_throttle {aircraft.level_throttle:g}); "
                f"expected at least {_throttle_for(aircraft, MIN_CLIMB_MPS):.2f} for a climb "
                f"of {MIN_CLIMB_MPS:g} m/s",
            )
        return phase

    def note(self, aircraft):
        """The climb asked faster than the phase's thrust sustains: the pilot climbs at what
        the thrust gives (_ClimbLaw) and the line says how fast that is."""
        rate_mps = aircraft.climb_rate_mps(self.throttle)
        if self.climb_mps <= rate_mps:
            return None
        needed = _throttle_for(aircraft, self.climb_mps)
        hint = (
            f"throttle {needed:.2f} would give {self.climb_mps:g} m/s"
            if needed <= 1.0
            else f"not even full thrust gives {self.climb_mps:g} m/s"
        )
        return (
            f"phase {self.name!r}: at throttle {self.throttle:g} the {aircraft.name} climbs at "
            f"about {rate_mps:.1f} m/s near the ground, not the climb_mps {self.climb_mps:g} "
            f"m/s asked; the pilot keeps its speed and climbs at what the thrust gives ({hint})"
        )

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
        """The height to climb over ``climb_mps``, or over the rate the thrust sustains
        (Aircraft.climb_rate_mps) if that is less."""
        rate_mps = min(self.climb_mps, max(aircraft.climb_rate_mps(self.throttle), MIN_CLIMB_MPS))
        return abs(self.alt_m - height_m) / rate_mps

    def height_after_m(self, height_m):
        return self.alt_m

    def begin(self, pilot, s, t_s):
        pilot.alt_hold_m = self.alt_m
        pilot.set_throttle(self.throttle)
        return _ClimbLaw(self, pilot)


class _ClimbLaw(Law):
    """The climb on energy (total energy control, Lambregts 1983): the phase's thrust sets
    the rate of the aircraft's specific energy h_E = h + V^2/(2 g) (V the speed relative to
    the air, the ground speed here: the scenarios fly in still air), and the pitch splits it
    between height and speed. The vertical speed commanded is the one that spends that rate
    on height while the calibrated airspeed returns to the one the climb began at, with the
    time constant SPEED_TAU_S:

        vs_cmd = dh_E/dt + (vc - vc_0) V / (g SPEED_TAU_S)

    (from dh_E/dt = v_up + V dV/dt / g with dV/dt = -(vc - vc_0)/SPEED_TAU_S), at most
    ``climb_mps`` and toward ``alt_m`` near the top, at least MIN_CLIMB_MPS: the climb keeps
    climbing, and an aircraft that cannot sustain even that loses speed until the envelope
    stops the flight (Climb.from_section refuses a thrust that cannot near the ground). The
    command moves by at most CLIMB_EASE_MPS2 each second. Pitch stays within
    [pitch_min_deg, pitch_max_deg]."""

    def __init__(self, phase, pilot):
        super().__init__(phase, pilot)
        self.pitch_range_rad = (
            math.radians(phase.pitch_min_deg),
            math.radians(phase.pitch_max_deg),
        )
        self.speed_ref_mps = None
        self.energy_height_m = None
        self.energy_rate_mps = None
        """dh_E/dt, low-passed over ENERGY_FILTER_S (m/s; None before the second sample)."""
        self.vs_cmd_mps = None
        """The vertical speed commanded, eased by CLIMB_EASE_MPS2 (m/s; None before)."""

    def step(self, s, t_s):
        phase, pilot = self.phase, self.pilot
        speed2 = s[V_ENU[0]] ** 2 + s[V_ENU[1]] ** 2 + s[V_ENU[2]] ** 2
        energy_height_m = s[ALT] + speed2 / (2.0 * STANDARD_GRAVITY_MPS2)
        if self.energy_height_m is None:
            self.speed_ref_mps = s[VC]
        else:
            rate = (energy_height_m - self.energy_height_m) / pilot.dt_s
            if self.energy_rate_mps is None:
                self.energy_rate_mps = rate
            self.energy_rate_mps += (rate - self.energy_rate_mps) * pilot.dt_s / ENERGY_FILTER_S
        self.energy_height_m = energy_height_m
        vs_cmd = pilot.vertical_speed_for_height(s, phase.alt_m, phase.climb_mps)
        if self.energy_rate_mps is not None:
            sustained = self.energy_rate_mps + (s[VC] - self.speed_ref_mps) * math.sqrt(speed2) / (
                STANDARD_GRAVITY_MPS2 * SPEED_TAU_S
            )
            vs_cmd = min(vs_cmd, max(sustained, MIN_CLIMB_MPS))
        if self.vs_cmd_mps is None:
            self.vs_cmd_mps = s[V_ENU[2]]
        step_mps = CLIMB_EASE_MPS2 * pilot.dt_s
        self.vs_cmd_mps += min(max(vs_cmd - self.vs_cmd_mps, -step_mps), step_mps)
        vs_cmd = self.vs_cmd_mps
        pitch = pilot.pitch_for_vertical_speed(s, vs_cmd, *self.pitch_range_rad)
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
