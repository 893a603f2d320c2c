"""Aircraft descriptions (``aircraft/NAME.yaml``): which JSBSim model a scenario flies and how.

Project-written, not JSBSim's XML: the model's name in the jsbsim wheel, its settled state on
the ground, its take-off numbers, the limits of its envelope, the pilot's gains and the IMU's
mounting point. Units are in the key names; angles in the file are degrees, in the dataclass
radians where the name says so.
"""

import math
from dataclasses import dataclass
from pathlib import Path

from ins_sim.files import checks, packaged
from ins_sim.files.yaml_keys import load_mapping


@dataclass(frozen=True)
class Gains:
    """The pilot's gains (pilot.py): elevator and aileron in normalised command units."""

    elevator_per_rad: float
    elevator_per_radps: float
    elevator_integral_per_rad: float
    aileron_per_rad: float
    aileron_per_radps: float
    rudder_per_rad: float
    steer_per_rad: float
    pitch_per_mps: float
    pitch_integral_per_m: float
    vertical_speed_per_m: float
    bank_per_rad: float
    throttle_per_mps: float
    throttle_integral_per_m: float


@dataclass(frozen=True)
class Aircraft:
    """One aircraft description; see aircraft/737.yaml for the meaning of each key."""

    name: str
    model: str
    cg_height_m: float
    settled_pitch_deg: float
    rotate_speed_mps: float
    rotation_elevator: float
    takeoff_flaps: float
    flaps_up_agl_m: float
    gear_up_agl_m: float
    min_speed_mps: float
    cruise_speed_mps: float
    cruise_throttle_min: float
    cruise_throttle_max: float
    level_throttle: float
    climb_mps_per_throttle: float
    stall_alpha_rad: float
    pitch_limit_rad: float
    bank_limit_rad: float
    ceiling_m: float
    lever_arm_m: tuple
    gains: Gains
    path: Path
    flightgear_aircraft: str = "ufo"
    """The aircraft FlightGear shows for this one (``fgfs --aircraft=``; docs/flightgear.md)."""

    def climb_rate_mps(self, throttle):
        """Vertical speed (m/s) the aircraft sustains at ``throttle`` (fraction of full
        thrust) at its climb speed near the ground, negative where it sinks. The rate of climb
        is the excess power over the weight, R/C = V (T - D) / W (Anderson, Introduction to
        Flight, section 6.8); at a given speed the drag is fixed and the thrust proportional
        to the throttle, so R/C is linear in the throttle: zero at ``level_throttle``,
        rising by ``climb_mps_per_throttle`` per unit of throttle (both measured on this
        project's flights, docs/jsbsim.md)."""
        return self.climb_mps_per_throttle * (throttle - self.level_throttle)


def load_aircraft(name_or_path, relative_to=None):
    """The Aircraft named ``name`` (the packaged aircraft/NAME.yaml) or read from a .yaml path.

    A path is taken relative to ``relative_to`` (the scenario's folder) when not absolute.
    """
    path = packaged.find("aircraft", name_or_path, relative_to)
    s = load_mapping(path)
    g = s.section("gains")
    gains = Gains(**{name: g.number(name, "command units") for name in Gains.__dataclass_fields__})
    g.done()
    aircraft = Aircraft(
        name=path.stem,
        model=s.text("model"),
        cg_height_m=s.number("cg_height_m", "m", low=0.0),
        settled_pitch_deg=s.number("settled_pitch_deg", "deg", low=-10.0, high=10.0),
        rotate_speed_mps=s.number("rotate_speed_mps", "m/s", low=0.0),
        rotation_elevator=s.number(
            "rotation_elevator", "normalised elevator command", low=-1.0, high=0.0
        ),
        takeoff_flaps=s.number("takeoff_flaps", "fraction of full flaps", low=0.0, high=1.0),
        flaps_up_agl_m=s.number("flaps_up_agl_m", "m", low=0.0),
        gear_up_agl_m=s.number("gear_up_agl_m", "m", low=0.0),
        min_speed_mps=s.number("min_speed_mps", "m/s", low=0.0),
        cruise_speed_mps=s.number("cruise_speed_mps", "m/s", low=0.0),
        cruise_throttle_min=s.number("cruise_throttle_min", "fraction", low=0.0, high=1.0),
        cruise_throttle_max=s.number("cruise_throttle_max", "fraction", low=0.0, high=1.0),
        level_throttle=s.number("level_throttle", "fraction", low=0.0, high=1.0),
        climb_mps_per_throttle=s.number(
            "climb_mps_per_throttle", "m/s per unit of throttle", low=0.0
        ),
        stall_alpha_rad=math.radians(s.number("stall_alpha_deg", "deg", low=1.0, high=40.0)),
        pitch_limit_rad=math.radians(s.number("pitch_limit_deg", "deg", low=1.0, high=60.0)),
        bank_limit_rad=math.radians(s.number("bank_limit_deg", "deg", low=1.0, high=80.0)),
        ceiling_m=s.number("ceiling_m", "m", low=0.0),
        lever_arm_m=s.vector("lever_arm_m", "m", default=(0.0, 0.0, 0.0)),
        gains=gains,
        path=path,
        flightgear_aircraft=checks.check_name(
            s.text("flightgear_aircraft", default="ufo"),
            path,
            "key flightgear_aircraft: FlightGear's aircraft name",
        ),
    )
    s.done()
    return aircraft
