"""The settings of a result as a reader sees them: the flight (run.json), its phases with
their targets, the sensor errors of the log navigated and the navigator's settings, as rows of
text with numbers rounded to what they mean.

Rounding: latitude and longitude to DEG_DECIMALS (1e-7 deg is 1.1 cm of latitude, a degree
being 111 km), heights to cm, times to 0.01 s, other numbers to SIGNIFICANT digits.
"""

from ins_sim.sensors.error_model import DESCRIPTIONS, MATRICES

DEG_DECIMALS = 7
SIGNIFICANT = 4
TARGETS = {
    "throttle": "throttle {}",
    "pitch_deg": "pitch {} deg",
    "until_agl_m": "until {} m above the runway",
    "alt_m": "to height {} m",
    "climb_mps": "climbing at {} m/s",
    "pitch_min_deg": "pitch ≥ {} deg",
    "pitch_max_deg": "pitch ≤ {} deg",
    "turn_deg": "turn {} deg",
    "heading_deg": "to heading {} deg",
    "bank_deg": "bank {} deg",
    "speed_mps": "at {} m/s",
    "duration_s": "for {} s",
    "max_s": "within {} s",
}
"""How each target of a phase (run.json ``phases[].targets``) reads, in this order."""
PHASE_HEADER = ["#", "phase", "kind", "start t, s", "navigation time, s", "length, s", "targets"]
ERROR_HEADER = ["sensor error", "unit", "z1", "z2", "z3"]


def number(x, digits=SIGNIFICANT):
    """A number to ``digits`` significant digits, plain where that is short; '-' for None."""
    if x is None:
        return "-"
    if isinstance(x, bool) or not isinstance(x, int | float):
        return str(x)
    return f"{float(x):.{digits}g}"


def fixed(x, decimals):
    """A number to ``decimals`` after the point; '-' for None or a non-number."""
    return f"{float(x):.{decimals}f}" if isinstance(x, int | float) else "-"


def _name_of(value, key="name"):
    return value.get(key, "-") if isinstance(value, dict) else "-" if value is None else str(value)


def start_text(start):
    """'55.9726999 deg N, 37.4147000 deg E, 191.12 m above the ellipsoid' of run.json's start."""
    if not isinstance(start, dict):
        return "-"
    parts = [
        f"{fixed(start.get('lat_deg'), DEG_DECIMALS)} deg N",
        f"{fixed(start.get('lon_deg'), DEG_DECIMALS)} deg E",
    ]
    if "alt_m" in start:
        parts.append(f"{fixed(start['alt_m'], 2)} m above the ellipsoid")
    return ", ".join(parts)


def liftoff_text(liftoff, nav_t0_s=None):
    """The lift-off of run.json: time, calibrated airspeed and, with ``nav_t0_s`` (the start
    of navigation), its navigation time."""
    if not isinstance(liftoff, dict):
        return "none"
    text = f"t = {fixed(liftoff.get('t_s'), 2)} s at {number(liftoff.get('vc_mps'))} m/s"
    if nav_t0_s is not None and isinstance(liftoff.get("t_s"), int | float):
        text += f" (navigation time {liftoff['t_s'] - nav_t0_s:.2f} s)"
    return text


def flight_rows(settings, nav_t0_s=None):
    """[(setting, value)] of run.json's flight: scenario, aircraft, start, times, IMU, seed,
    lift-off, versions; keys that are absent are left out."""
    rows = []
    if "scenario" in settings:
        where = settings.get("scenario_file")
        rows.append(("scenario", f"{settings['scenario']}" + (f" ({where})" if where else "")))
    if "aircraft" in settings:
        aircraft = settings["aircraft"]
        model = aircraft.get("jsbsim_model") if isinstance(aircraft, dict) else None
        rows.append(
            ("aircraft", _name_of(aircraft) + (f" (JSBSim model {model})" if model else ""))
        )
    if "start" in settings:
        rows.append(("start", start_text(settings["start"])))
    for key, label in (("settle_s", "settling on the ground"), ("align_s", "alignment")):
        if key in settings:
            rows.append((label, f"{number(settings[key])} s"))
    if "duration_s" in settings:
        cut = settings["duration_s"]
        rows.append(("flown", "every phase" if cut is None else f"{number(cut)} s after alignment"))
    imu = settings.get("imu")
    if isinstance(imu, dict):
        text = f"{number(imu.get('rate_hz'))} Hz"
        if isinstance(imu.get("lever_arm_m"), list):
            text += ", lever arm " + ", ".join(number(v) for v in imu["lever_arm_m"]) + " m"
        rows.append(("IMU", text))
    if "seed" in settings:
        rows.append(("seed", number(settings["seed"])))
    if "liftoff" in settings:
        rows.append(("lift-off", liftoff_text(settings["liftoff"], nav_t0_s)))
    versions = settings.get("versions")
    if isinstance(versions, dict):
        rows.append(("versions", ", ".join(f"{k} {v}" for k, v in versions.items())))
    return rows


def targets_text(targets):
    """A phase's targets as a phrase: 'to height 1190 m, climbing at 8 m/s, within 400 s'."""
    if not isinstance(targets, dict):
        return "-"
    parts = [TARGETS[k].format(number(targets[k])) for k in TARGETS if targets.get(k) is not None]
    return ", ".join(parts) or "-"


def phase_rows(settings, nav_t0_s, end_s):
    """Rows (PHASE_HEADER) of run.json's phases: number, name, kind, start (simulation time and
    navigation time), length up to the next phase or ``end_s``, and targets."""
    entries = [p for p in settings.get("phases") or [] if isinstance(p, dict)]
    rows = []
    for k, phase in enumerate(entries):
        start = phase.get("start_s")
        following = entries[k + 1].get("start_s") if k + 1 < len(entries) else end_s
        length = (
            following - start
            if isinstance(start, int | float) and isinstance(following, int | float)
            else None
        )
        rows.append(
            [
                str(k + 1),
                str(phase.get("name", "-")),
                str(phase.get("kind", "-")),
                fixed(start, 2),
                fixed(start - nav_t0_s, 2) if isinstance(start, int | float) else "-",
                fixed(length, 2),
                targets_text(phase.get("targets")),
            ]
        )
    return rows


def _term(key):
    """(what, unit) of a sensor-error setting, from its description "what, unit"."""
    description = DESCRIPTIONS[key]
    if key in MATRICES:  # "..., rad (9 values row by row, zero diagonal)"
        description = description[: description.rindex(" (")]
    text, _, unit = description.rpartition(", ")
    return text, unit


def sensor_error_rows(errors):
    """Rows (ERROR_HEADER) of the non-zero terms of a sensor-error setting (run.json's
    ``errors``); a misalignment matrix is one row per instrument axis z1, z2, z3."""
    rows = []
    for key in DESCRIPTIONS:
        value = errors.get(key)
        if not isinstance(value, list) or not any(_flat(value)):
            continue
        text, unit = _term(key)
        if key in MATRICES:
            for i, row in enumerate(value):
                rows.append([f"{text}, row z{i + 1}", unit] + [number(v) for v in row])
        else:
            rows.append([text, unit] + [number(v) for v in value])
    return rows


def _flat(value):
    return [v for item in value for v in (item if isinstance(item, list) else [item])]


def sensor_errors_line(name, entry):
    """'imu-tactical.txt: preset tactical, seed 1' of a sensor_errors entry of run.json."""
    preset = entry.get("preset")
    return (
        f"{entry.get('imu', name)}: "
        + (f"preset {preset}, " if preset else "")
        + f"seed {number(entry.get('seed'))}"
    )


def navigation_rows(navigation):
    """[(setting, value)] of the navigator's settings (nav.config.NavigatorConfig.settings)."""
    rows = [
        ("method", str(navigation.get("method", "-"))),
        ("gravity", str(navigation.get("gravity", "-"))),
        ("vertical channel", str(navigation.get("vertical", "free"))),
    ]
    altimeter = navigation.get("altimeter")
    if isinstance(altimeter, dict):
        rows.append(
            ("altimeter", ", ".join(f"{k} {number(v)}" for k, v in altimeter.items()) or "-")
        )
    if navigation.get("init") == "truth":
        rows.append(("alignment", "start from the truth (alignment skipped)"))
    elif "align_s" in navigation:
        rows.append(("alignment", f"{number(navigation['align_s'])} s"))
    if navigation.get("imu"):
        rows.append(("log navigated", str(navigation["imu"])))
    if navigation.get("name"):
        rows.append(("result name", str(navigation["name"])))
    return rows


def dotted_rows(value, prefix=""):
    """[(dotted key, text)] of a nested mapping, for a settings table of anything that is not a
    run's own settings (a class's, a grade's run): numbers rounded as ``number``, lists joined
    by commas, None as "-"."""
    if isinstance(value, dict) and value:
        rows = []
        for key, sub in value.items():
            rows += dotted_rows(sub, f"{prefix}.{key}" if prefix else str(key))
        return rows
    return [(prefix, _plain_text(value))]


def _plain_text(value):
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return number(value)
    if isinstance(value, (list, tuple)):
        return ", ".join(_plain_text(v) for v in value) or "-"
    if isinstance(value, dict):
        return "-"
    return str(value)
