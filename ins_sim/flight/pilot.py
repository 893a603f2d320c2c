"""The pilot: closed-loop controllers that fly a scenario's phases within the manual's limits.

Loops, outer to inner (run once per IMU sample, state in SI from jsbsim_fdm.FIELDS):
    height -> vertical speed -> pitch -> elevator      (climb, level, turns)
    heading -> bank -> aileron                          (turns; wings level otherwise)
    airspeed -> throttle, within the aircraft's cruise range (level, turns)
Pitch is held by a proportional-integral-derivative loop, bank by a proportional-derivative
one; the outer loops are proportional with an integrator started from the present value
(bumpless hand-over). On the ground the pedals hold the runway heading. A phase
that does not reach its target within ``max_s``, or a state outside the envelope (stall,
ground contact at flight speed, NaN, pitch or bank beyond the aircraft's limits), raises
FlightError naming the phase and the time.
"""

import math

from ins_sim.flight.jsbsim_fdm import FIELD
from ins_sim.flight.scenario import ALT_TOLERANCE_M, HEADING_TOLERANCE_DEG
from ins_sim.nav.attitude import wrap_rad

THETA, GAMMA, PSI = FIELD["theta_rad"], FIELD["gamma_rad"], FIELD["psi_rad"]
PITCH_RATE, ROLL_RATE = FIELD["rate_z1_radps"], FIELD["rate_z2_radps"]
ALT, V_UP, VC, AGL = FIELD["alt_m"], FIELD["v_up_mps"], FIELD["vc_mps"], FIELD["h_agl_m"]
WOW, ALPHA, BETA = FIELD["wow"], FIELD["alpha_rad"], FIELD["beta_rad"]

LEVEL_PITCH_RANGE_RAD = (math.radians(-5.0), math.radians(10.0))
"""Pitch the height-hold may command in level flight and turns (the manual: never above 15)."""
LEVEL_CLIMB_MPS = 5.0
"""Largest vertical speed the height-hold commands."""
PITCH_INTEGRAL_LIMIT_RAD_S = 0.5
"""Anti-windup bound of the pitch loop's integral, rad s."""
HOLD_BANK_RAD = math.radians(5.0)
"""Largest bank the heading-hold commands outside turns."""
ROLLED_OUT_RAD = math.radians(2.0)
"""A turn is over when the heading is reached and the bank is below this."""
ROTATION_HANDOVER_RAD = math.radians(3.0)
"""The rotation's fixed nose-up elevator gives way to the pitch loop this far below the
lift-off pitch."""
AIRBORNE_S = 0.5
"""Wheels off the ground this long: the aircraft has lifted off (a bounce is not a lift-off)."""


class FlightError(RuntimeError):
    """The flight failed: a crash, the envelope left, or a phase target never reached."""

    def __init__(self, phase, t_s, problem):
        self.phase = phase
        self.t_s = t_s
        self.problem = problem
        super().__init__(f"phase {phase!r} at t = {t_s:.2f} s: {problem}")


class Liftoff:
    """The lift-off of a flight: the wheels off the ground for AIRBORNE_S (a bounce is not a
    lift-off); its time and calibrated airspeed are those of the moment the wheels left."""

    def __init__(self):
        self.airborne = False
        self.t_s = None
        self.speed_mps = None
        self._off_ground_since = None

    def update(self, s, t_s):
        """Watch one state ``s`` at t_s; True if a wheel is on the ground."""
        if s[WOW] < 0.5:
            if self._off_ground_since is None:
                self._off_ground_since = (t_s, s[VC])
            if not self.airborne and t_s - self._off_ground_since[0] >= AIRBORNE_S:
                self.airborne = True
                self.t_s, self.speed_mps = self._off_ground_since
            return False
        self._off_ground_since = None
        return True


def _clip(x, low, high):
    return low if x < low else high if x > high else x


class Flier:
    """What fly.fly reads of whoever flies after the alignment: the phase being flown
    (``index`` into ``phase_names``, -1 during the alignment), each phase's start, the
    lift-off. Subclasses set ``phase_names``, ``name`` and ``keeps_crash``."""

    phase_names = ()

    def __init__(self):
        self.index = -1
        self.phase_starts = []
        self.liftoff = Liftoff()

    @property
    def phase_name(self):
        """Name of the phase being flown ('alignment' before the first)."""
        return self.phase_names[self.index] if self.index >= 0 else "alignment"

    @property
    def liftoff_s(self):
        """Lift-off time, s (None before)."""
        return self.liftoff.t_s

    @property
    def liftoff_speed_mps(self):
        """Calibrated airspeed at lift-off, m/s (None before)."""
        return self.liftoff.speed_mps


class Pilot(Flier):
    """Flies ``phases`` (scenario.Phase) of ``aircraft`` through ``fdm`` (jsbsim_fdm.Fdm),
    one ``step`` per sample of dt_s seconds."""

    def __init__(self, aircraft, phases, fdm, dt_s):
        super().__init__()
        self.aircraft = aircraft
        self.g = aircraft.gains
        self.phases = phases
        self.phase_names = tuple(p.name for p in phases)
        """Names of the phases, in order (the truth's phase column after 'alignment')."""
        self.fdm = fdm
        self.dt_s = dt_s
        self._flaps_out = False
        self._gear_down = True
        self._heading_rad = None
        self._heading_prev = None
        self.alt_hold_m = None
        self.heading_hold_rad = None
        self.throttle_now = 0.0

    name = "scripted"
    """The pilot recorded in run.json (a scripted run records none)."""
    keeps_crash = False
    """A failed scripted flight writes nothing (fly.fly raises FlightError)."""

    @property
    def airborne(self):
        """True once the aircraft has lifted off."""
        return self.liftoff.airborne

    def step(self, s, t_s):
        """Fly one sample from state ``s`` at time t_s; True when the last phase is done."""
        heading = -s[PSI]
        if self._heading_prev is None:
            self._heading_rad = heading
        else:
            self._heading_rad += wrap_rad(heading - self._heading_prev)
        self._heading_prev = heading
        if self.index < 0:
            self._begin(0, s, t_s)
        self._watch(s, t_s)
        phase = self.phases[self.index]
        if self._fly(phase, s, t_s):
            if self.index + 1 == len(self.phases):
                return True
            self._begin(self.index + 1, s, t_s)
        elif phase.max_s is not None and t_s - self.t0_s > phase.max_s:
            raise FlightError(
                phase.name,
                t_s,
                f"target not reached in {phase.max_s:g} s: {self._progress(phase, s)}",
            )
        return False

    def _begin(self, index, s, t_s):
        """Start phase ``index``: hand the loops over without a jump, set its targets."""
        ac = self.aircraft
        phase = self.phases[index]
        self.index = index
        self.t0_s = t_s
        self.phase_starts.append((phase.name, t_s))
        self._fly = getattr(self, f"_{phase.kind}")
        self.pitch_base_rad = s[THETA]
        self.pitch_integral = 0.0
        self.throttle_base = _clip(
            self.throttle_now, ac.cruise_throttle_min, ac.cruise_throttle_max
        )
        if phase.kind == "takeoff":
            self.alt_hold_m = None
            self.heading_hold_rad = self._heading_rad
            self.rotation_s = None
            self.rotated = False
            self.fdm.brakes(0.0)
            self.fdm.flaps(ac.takeoff_flaps)
            self._flaps_out = ac.takeoff_flaps > 0.0
        elif phase.alt_m is not None:
            self.alt_hold_m = phase.alt_m
        elif self.alt_hold_m is None:
            self.alt_hold_m = s[ALT]
        if phase.throttle is not None:
            self._throttle(phase.throttle)
        if phase.kind == "turn":
            self.heading_hold_rad = self._heading_rad + math.radians(phase.turn_deg)
        if phase.kind == "heading":
            self.heading_hold_rad = self._heading_rad + wrap_rad(
                math.radians(phase.heading_deg) - self._heading_rad
            )

    def _throttle(self, fraction):
        self.throttle_now = fraction
        self.fdm.throttle(fraction)

    def _watch(self, s, t_s):
        """Lift-off, gear and flaps, and the envelope."""
        ac = self.aircraft
        name = self.phase_name
        if not (s[ALT] == s[ALT] and s[THETA] == s[THETA] and s[VC] == s[VC]):
            raise FlightError(name, t_s, "the flight model's state is NaN")
        if self.liftoff.update(s, t_s) and self.airborne:
            raise FlightError(name, t_s, f"ground contact at {s[VC]:.1f} m/s after lift-off")
        if self.airborne:
            if self._gear_down and s[AGL] > ac.gear_up_agl_m:
                self.fdm.gear(False)
                self._gear_down = False
            if self._flaps_out and s[AGL] > ac.flaps_up_agl_m:
                self.fdm.flaps(0.0)
                self._flaps_out = False
            if s[ALPHA] > ac.stall_alpha_rad:
                raise FlightError(
                    name,
                    t_s,
                    f"stall: angle of attack {math.degrees(s[ALPHA]):.1f} deg "
                    f"above {math.degrees(ac.stall_alpha_rad):.1f} deg",
                )
            if s[VC] < ac.min_speed_mps:
                raise FlightError(
                    name,
                    t_s,
                    f"airspeed {s[VC]:.1f} m/s below the envelope's {ac.min_speed_mps:g} m/s",
                )
        if abs(s[THETA]) > ac.pitch_limit_rad or abs(s[GAMMA]) > ac.bank_limit_rad:
            raise FlightError(
                name,
                t_s,
                f"left the envelope: pitch {math.degrees(s[THETA]):.1f} deg, "
                f"bank {math.degrees(s[GAMMA]):.1f} deg",
            )

    def _attitude(self, s, pitch_cmd_rad, bank_cmd_rad):
        """Elevator and aileron toward the commanded pitch and bank; rudder against sideslip."""
        g = self.g
        error = pitch_cmd_rad - s[THETA]
        self.pitch_integral = _clip(
            self.pitch_integral + error * self.dt_s,
            -PITCH_INTEGRAL_LIMIT_RAD_S,
            PITCH_INTEGRAL_LIMIT_RAD_S,
        )
        elevator = (
            -g.elevator_per_rad * error
            - g.elevator_integral_per_rad * self.pitch_integral
            + g.elevator_per_radps * s[PITCH_RATE]
        )
        aileron = g.aileron_per_rad * (bank_cmd_rad - s[GAMMA]) - g.aileron_per_radps * s[ROLL_RATE]
        self.fdm.controls(_clip(elevator, -1.0, 1.0), _clip(aileron, -1.0, 1.0), self._rudder(s))

    def _rudder(self, s):
        """Pedals: the held heading on the ground, against sideslip in the air."""
        if s[WOW] > 0.5:
            rudder = self.g.steer_per_rad * (self.heading_hold_rad - self._heading_rad)
        else:
            rudder = self.g.rudder_per_rad * s[BETA]
        return _clip(rudder, -1.0, 1.0)

    def _pitch_for_height(self, s, alt_cmd_m, climb_mps, low_rad, high_rad):
        """Pitch command holding the vertical speed toward a height (integrator bumpless)."""
        g = self.g
        vs_cmd = _clip(g.vertical_speed_per_m * (alt_cmd_m - s[ALT]), -climb_mps, climb_mps)
        error = vs_cmd - s[V_UP]
        base = self.pitch_base_rad + g.pitch_integral_per_m * error * self.dt_s
        pitch = base + g.pitch_per_mps * error
        if low_rad < pitch < high_rad:
            self.pitch_base_rad = base
        return _clip(pitch, low_rad, high_rad)

    def _bank_for_heading(self, bank_rad):
        """Bank command turning toward the held heading, at most bank_rad either way."""
        return _clip(
            self.g.bank_per_rad * (self.heading_hold_rad - self._heading_rad), -bank_rad, bank_rad
        )

    def _hold_speed(self, s, speed_mps):
        g, ac = self.g, self.aircraft
        error = speed_mps - s[VC]
        self.throttle_base = _clip(
            self.throttle_base + g.throttle_integral_per_m * error * self.dt_s,
            ac.cruise_throttle_min,
            ac.cruise_throttle_max,
        )
        self._throttle(
            _clip(
                self.throttle_base + g.throttle_per_mps * error,
                ac.cruise_throttle_min,
                ac.cruise_throttle_max,
            )
        )

    def _takeoff(self, phase, s, t_s):
        """Ground run on the runway heading, a fixed nose-up elevator from the rotation speed
        (the manual's "+5 deg of elevator"), then the pitch loop to ``pitch_deg``."""
        ac, g = self.aircraft, self.g
        pitch_cmd = math.radians(phase.pitch_deg)
        if self.rotation_s is None and s[VC] >= ac.rotate_speed_mps:
            self.rotation_s = t_s
        if (
            self.rotation_s is not None
            and not self.rotated
            and s[THETA] >= pitch_cmd - ROTATION_HANDOVER_RAD
        ):
            self.rotated = True
            error = pitch_cmd - s[THETA]
            self.pitch_integral = _clip(
                (
                    -ac.rotation_elevator
                    - g.elevator_per_rad * error
                    + g.elevator_per_radps * s[PITCH_RATE]
                )
                / g.elevator_integral_per_rad,
                -PITCH_INTEGRAL_LIMIT_RAD_S,
                PITCH_INTEGRAL_LIMIT_RAD_S,
            )
        if self.rotated:
            self._attitude(s, pitch_cmd, self._bank_for_heading(HOLD_BANK_RAD))
        else:
            elevator = 0.0 if self.rotation_s is None else ac.rotation_elevator
            self.fdm.controls(elevator, 0.0, self._rudder(s))
        return self.airborne and s[AGL] >= phase.until_agl_m

    def _climb(self, phase, s, t_s):
        pitch = self._pitch_for_height(
            s,
            phase.alt_m,
            phase.climb_mps,
            math.radians(phase.pitch_min_deg),
            math.radians(phase.pitch_max_deg),
        )
        self._attitude(s, pitch, self._bank_for_heading(HOLD_BANK_RAD))
        return abs(s[ALT] - phase.alt_m) < ALT_TOLERANCE_M

    def _cruise(self, phase, s, bank_rad):
        """Hold the height and the airspeed; turn to the held heading at up to bank_rad."""
        pitch = self._pitch_for_height(s, self.alt_hold_m, LEVEL_CLIMB_MPS, *LEVEL_PITCH_RANGE_RAD)
        self._attitude(s, pitch, self._bank_for_heading(bank_rad))
        speed = phase.speed_mps if phase.speed_mps is not None else self.aircraft.cruise_speed_mps
        self._hold_speed(s, speed)

    def _level(self, phase, s, t_s):
        self._cruise(phase, s, HOLD_BANK_RAD)
        if t_s - self.t0_s < phase.duration_s:
            return False
        if abs(s[ALT] - self.alt_hold_m) > ALT_TOLERANCE_M:
            raise FlightError(
                phase.name,
                t_s,
                f"height {s[ALT]:.1f} m not held within {ALT_TOLERANCE_M:g} m "
                f"of {self.alt_hold_m:.1f} m",
            )
        return True

    def _turn(self, phase, s, t_s):
        self._cruise(phase, s, math.radians(phase.bank_deg))
        return (
            abs(self.heading_hold_rad - self._heading_rad) < math.radians(HEADING_TOLERANCE_DEG)
            and abs(s[GAMMA]) < ROLLED_OUT_RAD
        )

    _heading = _turn

    def _progress(self, phase, s):
        """How far the phase got, for the failure message."""
        if phase.kind == "takeoff":
            return (
                f"height {s[AGL]:.1f} m above the runway of {phase.until_agl_m:g} m, "
                f"airspeed {s[VC]:.1f} m/s"
            )
        if phase.kind == "climb":
            return f"height {s[ALT]:.1f} m of {phase.alt_m:g} m"
        short_deg = math.degrees(self.heading_hold_rad - self._heading_rad)
        return f"heading {short_deg:.1f} deg short of the target"
