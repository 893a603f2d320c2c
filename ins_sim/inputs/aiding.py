"""What an aided navigation adds to a run's input (inputs.run.NavigateInput): the GNSS fixes
and the receiver's noise the filter assumes, and the filter's IMU model (docs/formats.md,
"Aided navigation").

GNSS: ``gnss`` is a NAME, the run's ``gnss-NAME.csv`` (files.runs.gnss_file_name; ``gnss`` is
gnss.csv), or the path of any GNSS file (files.gnss_file). A file the run's run.json records
under ``gnss.NAME`` (sensors.gnss.record) gives the lever arm, the latency and the white
sigmas it was made with, so that the filter is matched to it; ``gnss_sigma_m`` and
``gnss_vel_sigma_mps`` override the sigmas; the file's per-row sigma columns override both
(the filter reads them row by row). A file the run does not record has no lever arm and no
latency, and its sigmas come from the parameters or from its own sigma columns.

IMU model: ``imu_model`` is a preset name (sensors.presets.PRESETS) or a YAML file of the keys
of a scenario's ``sensor_errors`` entry (``preset`` and the fields of
sensors.error_model.SensorErrors); by default, for imu-NAME.txt, the settings run.json
records under ``sensor_errors`` for that log (the matched filter). The ideal imu.txt has no
record: the filter is not told its errors are zero (a filter with no process noise trusts
the log forever), the parameter is asked for instead.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import checks, runs
from ins_sim.files.gnss_file import SIGMAS, VELOCITY, read_gnss
from ins_sim.files.yaml_keys import load_mapping
from ins_sim.sensors.error_model import SensorErrors, errors_from_mapping, recorded_errors
from ins_sim.sensors.gnss import MAX_SIGMA_M, MAX_VEL_SIGMA_MPS, settings_from_mapping
from ins_sim.sensors.presets import PRESETS

YAML_SUFFIXES = (".yaml", ".yml")
UNUSED_VEL_SIGMA_MPS = 1.0
"""The velocity sigma the filter is given for a file without velocities: it has no velocity
to weigh, but nav.aided.GnssNoise takes a positive sigma (m/s)."""


@dataclass(frozen=True)
class Aiding:
    """The GNSS file and its fixes (files.gnss_file.read_gnss), the noise the filter assumes
    of them (sigma_m: white position sigma horizontal per axis and vertical, m; vel_sigma_mps
    per axis, m/s; lever_arm_m in instrument axes, m; latency_s), the filter's IMU model and
    where each came from (text for the lines navigate prints and summary.json)."""

    gnss_path: Path
    fixes: pd.DataFrame
    sigma_m: tuple
    vel_sigma_mps: float
    lever_arm_m: tuple
    latency_s: float
    gnss_source: str
    errors: SensorErrors
    model_source: str
    unmodelled: tuple = ()
    """Errors the receiver's record has that the filter does not model (Gauss-Markov, outliers)."""

    def noise(self):
        """The filter's nav.aided.GnssNoise of these settings."""
        from ins_sim.nav.aided import GnssNoise

        return GnssNoise(
            sigma_h_m=self.sigma_m[0],
            sigma_v_m=self.sigma_m[1],
            vel_sigma_mps=self.vel_sigma_mps or UNUSED_VEL_SIGMA_MPS,
            lever_arm_m=self.lever_arm_m,
            latency_s=self.latency_s,
        )

    def record(self):
        """The aiding's settings as summary.json records them."""
        return {
            "gnss_file": self.gnss_path.name,
            "gnss_settings": self.gnss_source,
            "gnss_sigma_m": list(self.sigma_m),
            "gnss_vel_sigma_mps": self.vel_sigma_mps,
            "lever_arm_m": list(self.lever_arm_m),
            "latency_s": self.latency_s,
            "per_row_sigmas": [c for c in SIGMAS if c in self.fixes.columns],
            "imu_model": self.model_source,
        }


def gnss_path_of(inp, gnss):
    """(path, run.json name or None) of the GNSS file ``gnss``: a NAME of the run's
    gnss-NAME.csv, or the path of a file (one holding a '/' or ending in .csv); a bare file
    name not in the working folder is looked for in the run's folder."""
    if not isinstance(gnss, (str, Path)):
        raise InputError(
            Parameter("gnss"), f"expected a GNSS name or file, found {checks.shown(gnss)}"
        )
    text = str(gnss)
    folder = inp.run_dir or inp.imu_path.parent
    if isinstance(gnss, Path) or "/" in text or text.endswith(".csv"):
        path = Path(gnss)
        if not path.is_file() and len(path.parts) == 1 and (folder / path).is_file():
            path = folder / path
        if not path.is_file():
            raise InputError(path, f"no such GNSS file (here or in {folder})")
        return path, _recorded_name(inp, path)
    checks.check_name(text, Parameter("gnss"), "GNSS name")
    path = folder / runs.gnss_file_name(text)
    if not path.is_file():
        raise InputError(
            Parameter("gnss"),
            f"no GNSS fixes named {text!r}: {path} does not exist (make them with the gnss "
            f"command, named {text!r}, or give a GNSS file)",
        )
    return path, text if text in gnss_records(inp) else None


def gnss_records(inp):
    """run.json's gnss mapping (sensors.gnss.record per NAME); {} without one."""
    recorded = inp.settings.get("gnss") if inp.run_dir is not None else None
    if recorded is None:
        return {}
    if not isinstance(recorded, dict):
        raise InputError(
            inp.run_dir / runs.SETTINGS_NAME,
            f"key gnss should be a mapping of named settings, found {checks.shown(recorded)}",
        )
    return recorded


def recorded_receiver(inp, name, parameter):
    """(GnssSettings, seed or None) run.json records under gnss.``name``; InputError naming
    ``parameter`` when it records none of that name, or run.json's key of a bad value."""
    checks.check_name(name, Parameter(parameter), "GNSS name")
    recorded = gnss_records(inp)
    if name not in recorded or not isinstance(recorded[name], dict):
        raise InputError(
            Parameter(parameter),
            f"run.json records no GNSS settings named {name!r}"
            + (f"; it records {', '.join(recorded)}" if recorded else ""),
        )
    receiver = settings_from_mapping(
        recorded[name].get("settings"),
        inp.run_dir / runs.SETTINGS_NAME,
        label=lambda key: f"key gnss.{name}.settings.{key}",
        whole=f"key gnss.{name}.settings",
    )
    return receiver, recorded[name].get("seed")


def _recorded_name(inp, path):
    """The run.json name of a GNSS file given by its path, when it is the run's file."""
    if inp.run_dir is None or path.resolve().parent != inp.run_dir.resolve():
        return None
    for name, entry in gnss_records(inp).items():
        if isinstance(entry, dict) and entry.get("file") == path.name:
            return name
    return None


def positive_sigma(value, parameter, unit, high):
    """A sigma given as a parameter: finite, positive, at most ``high``."""
    value = checks.number(value, Parameter(parameter), None, unit, 0.0, high)
    if not value > 0.0:
        raise InputError(Parameter(parameter), f"a sigma must be positive, {unit}, found 0")
    return value


def sigma_pair(value):
    """gnss_sigma_m as (horizontal, vertical), m, each positive."""
    where = Parameter("gnss_sigma_m")
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        found = f"{len(value)} values" if isinstance(value, (list, tuple)) else checks.shown(value)
        raise InputError(where, f"expected 2 sigmas (horizontal, vertical) in m, found {found}")
    pair = checks.vector(value, where, "H,V", "m", size=2, axes="horizontal, vertical")
    return tuple(positive_sigma(x, "gnss_sigma_m", "m", MAX_SIGMA_M) for x in pair)


def _per_row(fixes, column):
    """The median of a per-row sigma column (what summary.json quotes), None without it."""
    return float(np.median(fixes[column].to_numpy())) if column in fixes.columns else None


def gnss_settings(inp, gnss, gnss_sigma_m=None, gnss_vel_sigma_mps=None):
    """(path, fixes, sigma_m, vel_sigma_mps, lever_arm_m, latency_s, source, unmodelled) of
    the GNSS aiding: the file and its fixes, the noise settings by the rules of the module's
    docstring, and what of its record the filter does not model; InputError naming the
    parameter, file or key of the first bad value."""
    path, name = gnss_path_of(inp, gnss)
    fixes = read_gnss(path)
    sigma_m = None if gnss_sigma_m is None else sigma_pair(gnss_sigma_m)
    vel = (
        None
        if gnss_vel_sigma_mps is None
        else positive_sigma(gnss_vel_sigma_mps, "gnss_vel_sigma_mps", "m/s", MAX_VEL_SIGMA_MPS)
    )
    arm, latency_s, unmodelled, source = (0.0, 0.0, 0.0), 0.0, (), f"{path.name}, no record"
    if name is not None:
        receiver, _ = recorded_receiver(inp, name, "gnss")
        arm, latency_s = receiver.lever_arm_m, receiver.latency_s
        source = f"run.json gnss.{name}"
        unmodelled = tuple(
            what
            for what, present in (
                ("Gauss-Markov position error", any(receiver.markov_sigma_m)),
                ("outliers (left to the gate)", receiver.outlier_rate > 0.0),
            )
            if present
        )
        for key, given, recorded in (
            ("gnss_sigma_m", sigma_m, receiver.sigma_m),
            ("gnss_vel_sigma_mps", vel, receiver.vel_sigma_mps),
        ):
            if given is None and np.all(np.asarray(recorded) > 0.0):
                if key == "gnss_sigma_m":
                    sigma_m = recorded
                else:
                    vel = recorded
    h, v = (_per_row(fixes, c) for c in ("sigma_h_m", "sigma_v_m"))
    if sigma_m is None and h is not None and v is not None:
        sigma_m = (h, v)
    if vel is None:
        vel = _per_row(fixes, "sigma_vel_mps")
    if vel is None and VELOCITY[0] not in fixes.columns:
        vel = 0.0  # a file without velocities has no velocity measurement: its sigma is unused
    missing = [
        key
        for key, value in (("gnss_sigma_m", sigma_m), ("gnss_vel_sigma_mps", vel))
        if value is None
    ]
    if missing:
        why = (
            f"run.json gnss.{name} records a zero sigma"
            if name is not None
            else f"{path.name} is not a GNSS file this run records and has no per-row sigmas"
        )
        raise InputError(
            Parameter(missing[0]),
            f"{why}: give the filter's GNSS noise with {' and '.join(map(named, missing))}",
        )
    return path, fixes, sigma_m, vel, arm, latency_s, source, unmodelled


def imu_model_of(inp, imu_model=None):
    """(SensorErrors, source text) of the filter's IMU model by the rules of the module's
    docstring; InputError naming the parameter, the file and key, or run.json's key."""
    if imu_model is not None:
        if not isinstance(imu_model, (str, Path)):
            raise InputError(
                Parameter("imu_model"),
                f"expected a preset name or a YAML file, found {checks.shown(imu_model)}",
            )
        text = str(imu_model)
        if isinstance(imu_model, str) and text in PRESETS:
            return errors_from_mapping({"preset": text}, Parameter("imu_model")), f"preset {text}"
        path = Path(imu_model)
        if path.suffix not in YAML_SUFFIXES and not path.is_file():
            raise InputError(
                Parameter("imu_model"),
                f"unknown preset {text!r} and no such file; expected one of "
                f"{', '.join(PRESETS)} or a YAML file of sensor errors",
            )
        if not path.is_file():
            raise InputError(path, "no such IMU model file")
        section = load_mapping(path)
        return errors_from_mapping(section.data, path), str(path)
    file_name = inp.imu_path.name
    settings_path = (inp.run_dir or inp.imu_path.parent) / runs.SETTINGS_NAME
    found = None if inp.run_dir is None else recorded_errors(inp.settings, file_name, settings_path)
    if found is not None:
        return found[1], f"run.json sensor_errors.{found[0]}"
    what = (
        f"{file_name} is the ideal log"
        if file_name == runs.IMU_NAME
        else f"run.json records no sensor errors for {file_name}"
    )
    raise InputError(
        Parameter("imu_model"),
        f"{what}: give the filter's IMU model with {named('imu_model')} PRESET or FILE.yaml "
        f"(presets: {', '.join(PRESETS)})",
    )


def resolve(inp, gnss, gnss_sigma_m=None, gnss_vel_sigma_mps=None, imu_model=None):
    """The Aiding of a NavigateInput: the GNSS fixes and noise (gnss_settings) and the IMU
    model (imu_model_of), every value checked."""
    path, fixes, sigma_m, vel, arm, latency_s, source, unmodelled = gnss_settings(
        inp, gnss, gnss_sigma_m, gnss_vel_sigma_mps
    )
    errors, model_source = imu_model_of(inp, imu_model)
    return Aiding(
        gnss_path=path,
        fixes=fixes,
        sigma_m=tuple(float(x) for x in sigma_m),
        vel_sigma_mps=float(vel),
        lever_arm_m=tuple(float(x) for x in arm),
        latency_s=float(latency_s),
        gnss_source=source,
        errors=errors,
        model_source=model_source,
        unmodelled=unmodelled,
    )
