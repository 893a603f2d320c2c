"""Scenarios (``scenarios/*.yaml``): declarative flights parsed into frozen dataclasses.

A scenario names the aircraft, the start on the runway, the settling and alignment times,
the IMU settings, a random seed, optional named sensor errors (``fly`` writes a log
imu-NAME.txt with each) and a list of phases the pilot flies in turn. Each phase has
a ``kind`` with its own keys, read by its class (flight.phases); every key carries its unit.
A bad file raises InputError naming the file, the key and what was expected.

The phases' limits (ALT_TOLERANCE_M, HEADING_TOLERANCE_DEG, BANK_RANGE_DEG,
CLIMB_PITCH_RANGE_DEG) are flight.phases' and are read from here too.
"""

from dataclasses import dataclass
from pathlib import Path

from ins_sim.constants import IMU_RATE_HZ, MAX_FLIGHT_S
from ins_sim.exceptions import Parameter
from ins_sim.files import checks, packaged
from ins_sim.files.yaml_keys import load_mapping
from ins_sim.flight.aircraft import Aircraft, load_aircraft
from ins_sim.flight.phases import ALT_TOLERANCE_M as ALT_TOLERANCE_M
from ins_sim.flight.phases import BANK_RANGE_DEG as BANK_RANGE_DEG
from ins_sim.flight.phases import CLIMB_PITCH_RANGE_DEG as CLIMB_PITCH_RANGE_DEG
from ins_sim.flight.phases import HEADING_TOLERANCE_DEG as HEADING_TOLERANCE_DEG
from ins_sim.flight.phases import KINDS, Takeoff
from ins_sim.sensors.error_model import errors_from_mapping
from ins_sim.sensors.gnss import settings_from_mapping

MIN_ALIGN_S = 180.0
"""The manual's alignment: three minutes or more (section 4.1)."""
MIN_SETTLE_S = 30.0
"""Residual gear oscillation lasts ~30 s after the start on the ground (docs/jsbsim.md)."""
MAX_SETTLE_S = 600.0
"""Longest settling: twenty times what the gear needs."""
MAX_LEVER_ARM_M = 100.0
"""Largest lever arm of the IMU on an axis, m: larger than any aircraft (a 747 is 71 m long)."""


@dataclass(frozen=True)
class Start:
    """The start on the runway: geodetic latitude, longitude (deg), the ground's height above
    the ellipsoid (m) and the aviation true heading (deg, clockwise from North)."""

    lat_deg: float
    lon_deg: float
    elevation_m: float
    heading_deg: float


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
    """(name, SensorErrors, preset or None) of each log with sensor errors ``fly`` also writes."""
    description: str = ""
    gnss: tuple = ()
    """(name, sensors.gnss.GnssSettings) of each file of GNSS fixes ``fly`` also writes."""
    notes: tuple = ()
    """Lines saying what the aircraft cannot do as the phases ask (Phase.note); ``fly``
    prints them."""


def _phase(s, aircraft, elevation_m):
    """One phase of ``phases``: its ``kind`` read, the rest by the kind's class."""
    kind = s.text("kind", choices=tuple(KINDS))
    return KINDS[kind].from_section(s, aircraft, elevation_m)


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


def _gnss(s):
    """The scenario's ``gnss``: NAME -> settings of sensors.gnss.settings_from_mapping; ``fly``
    writes gnss-NAME.csv for each, drawn with the scenario's seed."""
    out = []
    for name in s.data:
        checks.check_name(name, s.path, f"key {s.key(name)}: GNSS name")
        settings = settings_from_mapping(
            s.data[name], s.path, label=lambda key, name=name: f"key {s.key(name)}.{key}"
        )
        out.append((name, settings))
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
    settle_s = s.number(
        "settle_s",
        "s",
        low=MIN_SETTLE_S,
        high=MAX_SETTLE_S,
        why=" (the gear settles in about 30 s)",
    )
    align_s = s.number(
        "align_s",
        "s",
        low=MIN_ALIGN_S,
        high=MAX_FLIGHT_S,
        why=" (the manual aligns for 3 minutes or more)",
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
    if max(map(abs, imu.lever_arm_m)) > MAX_LEVER_ARM_M:
        imu_section.fail(
            "lever_arm_m",
            f"expected at most {MAX_LEVER_ARM_M:g} m on each axis (an aircraft's size), found "
            f"{list(imu.lever_arm_m)}",
        )
    imu_section.done()
    file_seed = s.seed("seed")
    sensor_errors = _sensor_errors(s.section("sensor_errors", default={}))
    gnss = _gnss(s.section("gnss", default={}))
    phases = tuple(_phase(p, aircraft, start.elevation_m) for p in s.sections("phases"))
    s.done()
    takeoffs = [k for k, p in enumerate(phases) if isinstance(p, Takeoff)]
    if takeoffs[:1] != [0] or len(takeoffs) > 1:
        k = 0 if takeoffs[:1] != [0] else takeoffs[1]
        s.fail(
            f"phases[{k}].kind",
            f"{phases[k].kind!r}: the aircraft starts on the runway, so the first phase, "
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
        gnss=gnss,
        notes=tuple(n for n in (p.note(aircraft) for p in phases) if n is not None),
    )
