"""A person at the controls: the pilot of a hand-flown run (the manual's section 4.1, where a
student flies the aircraft while the simulator records the inertial sensors).

``fly.fly`` runs the alignment as for a scripted flight (brakes on, engines idle, the
controls left alone whatever the person does); from its end, every sample HandPilot puts the
person's latest controls (Controls, read through a callable: FlightGear's or the keyboard's,
ins_sim.live) onto the flight model, notes the lift-off, and ends the flight at a crash. The
run up to the crash is kept (``keeps_crash``) and run.json says how it ended.

A crash, for a person who may also land: the flight model's state NaN; a touchdown sinking
faster than CRASH_SINK_MPS; the airframe on the ground (no wheel touching, the CG lower than
half its height on the gear: the aircraft lies on its side or its back).
"""

from dataclasses import dataclass

from ins_sim.flight.jsbsim_fdm import FIELD
from ins_sim.flight.pilot import Flier, FlightError

ALT, V_UP, AGL, WOW = FIELD["alt_m"], FIELD["v_up_mps"], FIELD["h_agl_m"], FIELD["wow"]
CRASH_SINK_MPS = 3.05
"""Sink rate at touchdown above which the landing is a crash: the limit descent velocity
light aeroplanes' landing gear is designed for, at most 10 ft/s (14 CFR 23.473(d))."""
AIRFRAME_ON_GROUND = 0.5
"""With no wheel on the ground, a CG below this fraction of its height on the gear means
the airframe touches the ground."""
PHASE_NAME = "hand-flown"
"""The truth's phase column after the alignment."""


@dataclass(frozen=True)
class Controls:
    """A person's controls in the flight model's signs (jsbsim_fdm.Fdm): elevator, aileron and
    rudder normalised to [-1, 1] (positive elevator nose down, positive aileron right wing
    down, positive rudder yaws left), throttle, brakes and flaps in [0, 1], the gear lever."""

    elevator: float = 0.0
    aileron: float = 0.0
    rudder: float = 0.0
    throttle: float = 0.0
    brakes: float = 1.0
    flaps: float = 0.0
    gear_down: bool = True


def _clip(x, low, high):
    x = float(x)
    if x != x:
        return 0.0
    return low if x < low else high if x > high else x


class HandPilot(Flier):
    """Puts ``controls()`` (a callable returning Controls) on ``fdm`` each sample after the
    alignment; ``name`` (fgfs, keyboard) is the pilot run.json records."""

    keeps_crash = True
    phase_names = (PHASE_NAME,)

    def __init__(self, aircraft, fdm, controls, name):
        super().__init__()
        self.aircraft = aircraft
        self.fdm = fdm
        self.controls = controls
        self.name = name
        self._on_ground = True

    def step(self, s, t_s):
        """Watch state ``s`` at t_s for a crash, then apply the person's controls. Never
        finishes by itself: the person ends the flight (the live session's sample)."""
        if self.index < 0:
            self.index = 0
            self.phase_starts.append((PHASE_NAME, t_s))
        self._watch(s, t_s)
        c = self.controls()
        fdm = self.fdm
        fdm.controls(
            _clip(c.elevator, -1.0, 1.0), _clip(c.aileron, -1.0, 1.0), _clip(c.rudder, -1.0, 1.0)
        )
        fdm.throttle(_clip(c.throttle, 0.0, 1.0))
        fdm.brakes(_clip(c.brakes, 0.0, 1.0))
        fdm.flaps(_clip(c.flaps, 0.0, 1.0))
        fdm.gear(bool(c.gear_down))
        return False

    def _watch(self, s, t_s):
        if s[ALT] != s[ALT] or s[AGL] != s[AGL]:
            raise FlightError(PHASE_NAME, t_s, "the flight model's state is NaN")
        on_ground = self.liftoff.update(s, t_s)
        if on_ground and not self._on_ground and s[V_UP] < -CRASH_SINK_MPS:
            raise FlightError(
                PHASE_NAME,
                t_s,
                f"touchdown sinking at {-s[V_UP]:.1f} m/s, above {CRASH_SINK_MPS} m/s",
            )
        self._on_ground = on_ground
        if not on_ground and s[AGL] < AIRFRAME_ON_GROUND * self.aircraft.cg_height_m:
            raise FlightError(
                PHASE_NAME,
                t_s,
                f"the airframe hit the ground (CG {s[AGL]:.2f} m above it, no wheel touching)",
            )
