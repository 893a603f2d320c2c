"""Scenarios (``scenarios/*.yaml``): declarative flights parsed into frozen dataclasses.

A scenario names the aircraft, the start on the runway, the settling and alignment times,
the IMU settings, a random seed, optional named sensor errors (``fly`` writes a log
imu-NAME.txt with each) and a list of phases the pilot flies in turn. Each phase has
a ``kind`` with its own keys (PHASE_KEYS); every key carries its unit. A bad file raises
InputError naming the file, the key and what was expected.
"""

import re
from dataclasses import dataclass
from pathlib import Path

from ins_sim.constants import IMU_RATE_HZ
from ins_sim.exceptions import Parameter
from ins_sim.files import checks, packaged
from ins_sim.files.yaml_keys import load_mapping
from ins_sim.flight.aircraft import Aircraft, load_aircraft
from ins_sim.sensors.error_model import errors_from_mapping

PHASE_NAME = re.compile(r"[^,\"\r\n]+")
MIN_ALIGN_S = 180.0
"""The manual's alignment: three minutes or more (section 4.1)."""
MIN_SETTLE_S = 30.0
"""Residual gear oscillation lasts ~30 s after the start on the ground (docs/jsbsim.md)."""
BANK_RANGE_DEG = (5.0, 15.0)
"""The manual's turns: 5-15 deg of bank."""
CLIMB_PITCH_RANGE_DEG = (2.0, 8.0)
"""The manual's climb: pitch held within 2-8 deg."""

PHASE_KEYS = {
    "takeoff": {"required": ("throttle", "pitch_deg", "until_agl_m", "max_s"), "optional": ()},
    "climb": {
        "required": ("alt_m", "throttle", "max_s"),
        "optional": ("climb_mps", "pitch_min_deg", "pitch_max_deg"),
    },
    "level": {"required": ("duration_s",), "optional": ("alt_m", "speed_mps")},
    "turn": {"required": ("turn_deg", "bank_deg", "max_s"), "optional": ("speed_mps",)},
    "heading": {"required": ("heading_deg", "bank_deg", "max_s"), "optional": ("speed_mps",)},
}
"""The keys of each kind of phase, besides ``name`` and ``kind``."""

DEFAULT_CLIMB_MPS = 8.0
ALT_TOLERANCE_M = 15.0
"""A climb has reached its height, and a level phase held it, within this distance."""
HEADING_TOLERANCE_DEG = 1.0
"""A turn has reached its heading within this angle."""


@dataclass(frozen=True)
class Start:
    """The start on the runway: geodetic latitude, longitude (deg), the ground's height above
    the ellipsoid (m) and the aviation true heading (deg, clockwise from North)."""

    lat_deg: float
    lon_deg: float
    elevation_m: float
    heading_deg: float


@dataclass(frozen=True)
class Phase:
    """One phase of the flight; the fields its kind does not use are None.

    takeoff: brakes off at ``throttle``, rotate at the aircraft's speed to ``pitch_deg``,
      done at ``until_agl_m`` above the runway;
    climb: fixed ``throttle``, vertical speed up to ``climb_mps`` by pitch within
      [pitch_min_deg, pitch_max_deg], done within ALT_TOLERANCE_M of ``alt_m`` (ellipsoidal);
    level: hold ``alt_m`` (default: the height already held, else the one at its start) and
      ``speed_mps`` for ``duration_s``;
    turn: a coordinated turn of ``turn_deg`` (positive to the right) at ``bank_deg``;
    heading: turn the shorter way to the aviation heading ``heading_deg`` at ``bank_deg``.
    Every phase but level fails if its target is not reached within ``max_s``.
    """

    name: str
    kind: str
    max_s: float | None = None
    throttle: float | None = None
    pitch_deg: float | None = None
    until_agl_m: float | None = None
    alt_m: float | None = None
    climb_mps: float | None = None
    pitch_min_deg: float | None = None
    pitch_max_deg: float | None = None
    duration_s: float | None = None
    speed_mps: float | None = None
    turn_deg: float | None = None
    heading_deg: float | None = None
    bank_deg: float | None = None


@dataclass(frozen=True)
class Imu:
    """IMU settings: the log's rate and the sensor's offset from the CG (instrument axes, m)."""

    rate_hz: float
    lever_arm_m: tuple


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario file."""

    name: str
    aircraft: Aircraft
    start: Start
    settle_s: float
    align_s: float
    phases: tuple
    imu: Imu
    seed: int
    path: Path
    sensor_errors: tuple = ()
    description: str = ""
    """(name, SensorErrors, preset or None) of each log with sensor errors ``fly`` also writes."""


def _phase(s, aircraft, elevation_m):
    kind = s.text("kind", choices=tuple(PHASE_KEYS))
    keys = PHASE_KEYS[kind]
    given = set(keys["required"]) | set(keys["optional"])
    values = {"name": s.text("name"), "kind": kind}
    if not PHASE_NAME.fullmatch(values["name"]):
        s.fail(
            "name",
            f"{values['name']!r}: expected a phase name without commas, quotes or line breaks "
            "(it is a column of truth.csv)",
        )

    def want(key, unit, **limits):
        if key in given:
            values[key] = (
                s.number(key, unit, **limits)
                if key in keys["required"]
                else s.number(key, unit, default=None, **limits)
            )

    want("max_s", "s", low=1.0)
    want("throttle", "fraction of full thrust", low=0.0, high=1.0)
    want(
        "pitch_deg",
        "deg",
        low=CLIMB_PITCH_RANGE_DEG[0],
        high=CLIMB_PITCH_RANGE_DEG[1],
        why=" (the manual's climb)",
    )
    want("until_agl_m", "m", low=aircraft.gear_up_agl_m, high=1000.0)
    want(
        "alt_m",
        "m",
        low=elevation_m + 100.0,
        high=aircraft.ceiling_m,
        why=f" (100 m above the runway to the {aircraft.name}'s ceiling)",
    )
    want("climb_mps", "m/s", low=1.0, high=25.0)
    want(
        "pitch_min_deg",
        "deg",
        low=CLIMB_PITCH_RANGE_DEG[0],
        high=CLIMB_PITCH_RANGE_DEG[1],
        why=" (the manual's climb)",
    )
    want(
        "pitch_max_deg",
        "deg",
        low=CLIMB_PITCH_RANGE_DEG[0],
        high=CLIMB_PITCH_RANGE_DEG[1],
        why=" (the manual's climb)",
    )
    want("duration_s", "s", low=0.0)
    want(
        "speed_mps",
        "m/s",
        low=aircraft.min_speed_mps,
        high=300.0,
        why=f" (the {aircraft.name}'s envelope)",
    )
    want("turn_deg", "deg", low=-3600.0, high=3600.0)
    want("heading_deg", "deg", low=0.0, high=360.0)
    want(
        "bank_deg",
        "deg",
        low=BANK_RANGE_DEG[0],
        high=BANK_RANGE_DEG[1],
        why=" (the manual's turns)",
    )
    s.done()
    if kind == "climb":
        for key, default in (
            ("climb_mps", DEFAULT_CLIMB_MPS),
            ("pitch_min_deg", CLIMB_PITCH_RANGE_DEG[0]),
            ("pitch_max_deg", CLIMB_PITCH_RANGE_DEG[1]),
        ):
            if values[key] is None:
                values[key] = default
        if values["pitch_min_deg"] > values["pitch_max_deg"]:
            s.fail(
                "pitch_min_deg",
                f"{values['pitch_min_deg']:g} deg is above pitch_max_deg "
                f"{values['pitch_max_deg']:g} deg",
            )
    if kind == "turn" and values["turn_deg"] == 0.0:
        s.fail(
            "turn_deg",
            "a turn of 0 deg has no target; expected a nonzero angle (positive to the right)",
        )
    return Phase(**values)


def _sensor_errors(s):
    """The scenario's ``sensor_errors``: NAME -> settings of error_model.errors_from_mapping
    (a ``preset`` and SensorErrors fields); ``fly`` writes imu-NAME.txt for each."""
    out = []
    for name in s.data:
        checks.check_name(name, s.path, f"key {s.key(name)}: sensor-error name")
        mapping = s.data[name]
        errors = errors_from_mapping(
            mapping, s.path, label=lambda key, name=name: f"key {s.key(name)}.{key}"
        )
        out.append((name, errors, mapping.get("preset")))
        s.used.add(name)
    return tuple(out)


def load_scenario(path, seed=None):
    """Parse a scenario: a packaged scenario's name (``takeoff``) or a YAML file's path;
    ``seed`` overrides the file's random seed."""
    path = packaged.find("scenarios", path)
    if seed is not None:
        seed = checks.check_seed(seed, Parameter("seed"))
    s = load_mapping(path)
    name = checks.check_name(
        s.text("name"), path, "key name: scenario name (it names the run directory runs/NAME)"
    )
    description = s.text("description", default="")
    aircraft = load_aircraft(s.text("aircraft", default="737"), relative_to=path.parent)
    st = s.section("start")
    start = Start(
        lat_deg=st.number("lat_deg", "deg", low=-80.0, high=80.0),
        lon_deg=st.number("lon_deg", "deg", low=-180.0, high=360.0),
        elevation_m=st.number("elevation_m", "m", low=-400.0, high=5000.0),
        heading_deg=st.number("heading_deg", "deg", low=0.0, high=360.0),
    )
    st.done()
    settle_s = s.number("settle_s", "s", low=MIN_SETTLE_S, why=" (the gear settles in about 30 s)")
    align_s = s.number(
        "align_s", "s", low=MIN_ALIGN_S, why=" (the manual aligns for 3 minutes or more)"
    )
    imu_section = s.section("imu", default={})
    imu = Imu(
        rate_hz=imu_section.number(
            "rate_hz",
            "Hz",
            default=IMU_RATE_HZ,
            low=IMU_RATE_HZ,
            high=IMU_RATE_HZ,
            why=" (the practicum's log rate)",
        ),
        lever_arm_m=imu_section.vector("lever_arm_m", "m", default=aircraft.lever_arm_m),
    )
    imu_section.done()
    file_seed = s.seed("seed")
    sensor_errors = _sensor_errors(s.section("sensor_errors", default={}))
    phases = tuple(_phase(p, aircraft, start.elevation_m) for p in s.sections("phases"))
    s.done()
    kinds = [p.kind for p in phases]
    if kinds[0] != "takeoff" or "takeoff" in kinds[1:]:
        k = 0 if kinds[0] != "takeoff" else kinds.index("takeoff", 1)
        s.fail(
            f"phases[{k}].kind",
            f"{kinds[k]!r}: the aircraft starts on the runway, so the first phase, "
            "and only the first, is a takeoff",
        )
    names = [p.name for p in phases]
    for k, n in enumerate(names):
        if names.index(n) != k:
            s.fail(f"phases[{k}].name", f"phase name {n!r} is used twice; expected unique names")
    return Scenario(
        name=name,
        aircraft=aircraft,
        start=start,
        settle_s=settle_s,
        align_s=align_s,
        phases=phases,
        imu=imu,
        seed=file_seed if seed is None else seed,
        path=path,
        sensor_errors=sensor_errors,
        description=description,
    )
