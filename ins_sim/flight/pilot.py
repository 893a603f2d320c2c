"""The pilot: closed-loop controllers that fly a scenario's phases within the manual's limits.

Loops, outer to inner (run once per IMU sample, state in SI from jsbsim_fdm.FIELDS):
    height -> vertical speed -> pitch -> elevator      (level, turns)
    energy rate, height -> vertical speed -> pitch      (climb: flight.phases._ClimbLaw)
    heading -> bank -> aileron                          (turns; wings level otherwise)
    airspeed -> throttle, within the aircraft's cruise range (level, turns)
Pitch is held by a proportional-integral-derivative loop, bank by a proportional-derivative
one; the outer loops are proportional with an integrator started from the present value
(bumpless hand-over). On the ground the pedals hold the runway heading. Each phase's kind
(flight.phases) sets the loops' targets when the phase begins and flies it on these loops.
A phase that does not reach its target within ``max_s``, or a state outside the envelope
(stall, ground contact at flight speed, NaN, pitch or bank beyond the aircraft's limits),
raises FlightError naming the phase and the time.
"""

import math

from ins_sim.flight.jsbsim_fdm import FIELD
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
FLAPS_RETRACT_S = 40.0
"""Seconds to retract full flaps, step by step as a pilot does: the lift the flaps take away
is made up by pitch slowly enough for the vertical-speed loop to follow (retracted at once,
the 737's take-off flaps cost some 20 m of height)."""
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
    """Flies ``phases`` (flight.phases.Phase) of ``aircraft`` through ``fdm``
    (jsbsim_fdm.Fdm), one ``step`` per sample of dt_s seconds.

    What the phases' control laws (flight.phases.Law) share is here: the loops
    (``attitude``, ``pitch_for_height``, ``bank_for_heading``, ``hold_speed``, ``cruise``)
    and the targets they hold, ``alt_hold_m`` (ellipsoidal, m) and ``heading_hold_rad``
    (aviation heading, unwrapped like ``heading_rad``).
    """

    def __init__(self, aircraft, phases, fdm, dt_s):
        super().__init__()
        self.aircraft = aircraft
        self.g = aircraft.gains
        self.phases = phases
        self.phase_names = tuple(p.name for p in phases)
        """Names of the phases, in order (the truth's phase column after 'alignment')."""
        self.fdm = fdm
        self.dt_s = dt_s
        self._flaps = 0.0
        """The flap command (fraction of full flaps)."""
        self._gear_down = True
        self.heading_rad = None
        """The aviation heading (rad), unwrapped: turns of more than a half circle add up."""
        self._heading_prev = None
        self._law = None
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
            self.heading_rad = heading
        else:
            self.heading_rad += wrap_rad(heading - self._heading_prev)
        self._heading_prev = heading
        if self.index < 0:
            self._begin(0, s, t_s)
        self._watch(s, t_s)
        phase = self.phases[self.index]
        if self._law.step(s, t_s):
            if self.index + 1 == len(self.phases):
                return True
            self._begin(self.index + 1, s, t_s)
        elif phase.max_s is not None and t_s - self.t0_s > phase.max_s:
            raise FlightError(
                phase.name,
                t_s,
                f"target not reached in {phase.max_s:g} s: {self._law.progress(s)}",
            )
        return False

    def _begin(self, index, s, t_s):
        """Start phase ``index``: hand the loops over without a jump; the phase sets its
        targets and gives its control law."""
        ac = self.aircraft
        phase = self.phases[index]
        self.index = index
        self.t0_s = t_s
        self.phase_starts.append((phase.name, t_s))
        self.pitch_base_rad = s[THETA]
        self.pitch_integral = 0.0
        self.throttle_base = _clip(
            self.throttle_now, ac.cruise_throttle_min, ac.cruise_throttle_max
        )
        self._law = phase.begin(self, s, t_s)

    def set_throttle(self, fraction):
        """Set the throttle (fraction of full thrust)."""
        self.throttle_now = fraction
        self.fdm.throttle(fraction)

    def set_takeoff_configuration(self):
        """Brakes off and the aircraft's take-off flaps (``_watch`` retracts them above
        flaps_up_agl_m, over FLAPS_RETRACT_S)."""
        ac = self.aircraft
        self.fdm.brakes(0.0)
        self.fdm.flaps(ac.takeoff_flaps)
        self._flaps = ac.takeoff_flaps

    def hold_height(self, s, alt_m=None):
        """Hold ``alt_m`` (ellipsoidal, m); None keeps the height already held, or holds the
        height of state ``s`` if there is none."""
        if alt_m is not None:
            self.alt_hold_m = alt_m
        elif self.alt_hold_m is None:
            self.alt_hold_m = s[ALT]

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
            if self._flaps > 0.0 and s[AGL] > ac.flaps_up_agl_m:
                self._flaps = max(0.0, self._flaps - self.dt_s / FLAPS_RETRACT_S)
                self.fdm.flaps(self._flaps)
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

    def attitude(self, s, pitch_cmd_rad, bank_cmd_rad):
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
        self.fdm.controls(_clip(elevator, -1.0, 1.0), _clip(aileron, -1.0, 1.0), self.rudder(s))

    def rudder(self, s):
        """Pedals: the held heading on the ground, against sideslip in the air."""
        if s[WOW] > 0.5:
            rudder = self.g.steer_per_rad * (self.heading_hold_rad - self.heading_rad)
        else:
            rudder = self.g.rudder_per_rad * s[BETA]
        return _clip(rudder, -1.0, 1.0)

    def vertical_speed_for_height(self, s, alt_cmd_m, climb_mps):
        """Vertical speed (m/s) toward the height alt_cmd_m, at most climb_mps either way."""
        return _clip(self.g.vertical_speed_per_m * (alt_cmd_m - s[ALT]), -climb_mps, climb_mps)

    def pitch_for_height(self, s, alt_cmd_m, climb_mps, low_rad, high_rad):
        """Pitch command holding the vertical speed toward a height (integrator bumpless)."""
        return self.pitch_for_vertical_speed(
            s, self.vertical_speed_for_height(s, alt_cmd_m, climb_mps), low_rad, high_rad
        )

    def pitch_for_vertical_speed(self, s, vs_cmd_mps, low_rad, high_rad):
        """Pitch command toward the vertical speed vs_cmd_mps (m/s) within [low_rad, high_rad];
        the integrator stops while the command is clipped (anti-windup), and starts from
        the pitch at the phase's start (bumpless)."""
        g = self.g
        error = vs_cmd_mps - s[V_UP]
        base = self.pitch_base_rad + g.pitch_integral_per_m * error * self.dt_s
        pitch = base + g.pitch_per_mps * error
        if low_rad < pitch < high_rad:
            self.pitch_base_rad = base
        return _clip(pitch, low_rad, high_rad)

    def bank_for_heading(self, bank_rad):
        """Bank command turning toward the held heading, at most bank_rad either way."""
        return _clip(
            self.g.bank_per_rad * (self.heading_hold_rad - self.heading_rad), -bank_rad, bank_rad
        )

    def hold_speed(self, s, speed_mps):
        """Throttle toward the calibrated airspeed ``speed_mps`` (m/s), within the cruise
        range."""
        g, ac = self.g, self.aircraft
        error = speed_mps - s[VC]
        self.throttle_base = _clip(
            self.throttle_base + g.throttle_integral_per_m * error * self.dt_s,
            ac.cruise_throttle_min,
            ac.cruise_throttle_max,
        )
        self.set_throttle(
            _clip(
                self.throttle_base + g.throttle_per_mps * error,
                ac.cruise_throttle_min,
                ac.cruise_throttle_max,
            )
        )

    def cruise(self, s, bank_rad, speed_mps):
        """Hold the height and the airspeed ``speed_mps`` (m/s); turn to the held heading at up
        to bank_rad."""
        pitch = self.pitch_for_height(s, self.alt_hold_m, LEVEL_CLIMB_MPS, *LEVEL_PITCH_RANGE_RAD)
        self.attitude(s, pitch, self.bank_for_heading(bank_rad))
        self.hold_speed(s, speed_mps)

    def hand_over_pitch(self, s, pitch_cmd_rad, elevator):
        """Start the pitch loop's integral where the loop, toward ``pitch_cmd_rad`` from state
        ``s``, commands ``elevator``: the hand-over from a fixed elevator without a jump."""
        g = self.g
        error = pitch_cmd_rad - s[THETA]
        self.pitch_integral = _clip(
            (-elevator - g.elevator_per_rad * error + g.elevator_per_radps * s[PITCH_RATE])
            / g.elevator_integral_per_rad,
            -PITCH_INTEGRAL_LIMIT_RAD_S,
            PITCH_INTEGRAL_LIMIT_RAD_S,
        )
