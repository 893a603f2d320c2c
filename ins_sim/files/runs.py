"""Run directories (docs/formats.md): a flight's ``imu.txt``, ``truth.csv`` and ``run.json``,
the names of the result files beside them, which folders a new run may replace, reading
run.json's keys, and writing a run whole. How ``navigate`` finds its input (flags over
run.json) is inputs.run."""

import hashlib
import json
import platform
from pathlib import Path

import numpy as np

from ins_sim.constants import IMU_RATE_HZ
from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import atomic, checks, imu_log, run_json, tables
from ins_sim.files.bounded import open_error
from ins_sim.version import __version__

RUNS_DIR = Path("runs")
IMU_NAME = "imu.txt"
TRUTH_NAME = "truth.csv"
SETTINGS_NAME = "run.json"
RESULT_FILES = {
    "nav": "nav.csv",
    "errors": "errors.csv",
    "summary": "summary.json",
    "report_html": "report.html",
    "report_png": "report.png",
    "filter": "filter.csv",
    "updates": "updates.csv",
    "smoothed": "nav-smoothed.csv",
    "smoothed_filter": "filter-smoothed.csv",
    "manifest": "result.json",
}
"""Files of one navigation result; with a result name NAME each takes the suffix -NAME before
a SMOOTHED suffix (nav-NAME.csv, nav-NAME-smoothed.csv). An aided navigation adds filter.csv
and updates.csv, and with its smoother the smoothed trajectory and its sigmas. The manifest
lists the others with their digests and is put in place first: a set is whole when its files
match it."""
SMOOTHED = "-smoothed"
"""The suffix of the smoother's files; a result name may not end in it (nav-smoothed.csv would
be the smoothed trajectory of the unnamed result and the navigation named "smoothed")."""
DIGEST_CHARS = 16
"""Hex digits of SHA-256 kept in a flight's identity and a manifest (64 bits)."""
TRUTH_DECIMALS = {"heading_deg": 8, "vc_mps": 4, "h_agl_m": 4}
"""Digits after the point of truth.csv's extra columns of a flight."""


def corrupted_name(name):
    """File name of the log with the sensor errors NAME: imu-NAME.txt."""
    return f"imu-{name}.txt"


GNSS_NAME = "gnss"
"""The name of a run's GNSS fixes when none is given."""


def gnss_file_name(name):
    """File name of the GNSS fixes NAME of a run: gnss.csv for GNSS_NAME, else
    gnss-NAME.csv (as nav.csv and nav-NAME.csv)."""
    return "gnss.csv" if name == GNSS_NAME else f"gnss-{name}.csv"


def result_paths(out_dir, name=None, parameter="name"):
    """{kind: path} of the files of one navigation result (RESULT_FILES); a result ``name``
    (checks.check_name; a bad one named as ``parameter``) gives nav-NAME.csv, errors-NAME.csv
    and so on."""
    if name is not None:
        checks.check_name(name, Parameter(parameter), "result name")
        if name == SMOOTHED[1:] or name.endswith(SMOOTHED):
            raise InputError(
                Parameter(parameter),
                f"result name {name!r} may not end in {SMOOTHED[1:]!r}: it would name the "
                "smoother's files of another result",
            )
    paths = {}
    for kind, file_name in RESULT_FILES.items():
        stem, ext = file_name.split(".")
        base = stem.removesuffix(SMOOTHED)
        suffix = stem[len(base) :]
        paths[kind] = Path(out_dir) / (f"{base}-{name}{suffix}.{ext}" if name else file_name)
    return paths


SHOWN_FOREIGN = 5
"""Files named in a refusal to replace before "and N more"."""


def recorded_file(settings, key, name, field):
    """The file name run.json's ``key``.NAME entry records under ``field`` (gnss.NAME's file,
    sensor_errors.NAME's imu), or None."""
    entries = settings.get(key)
    entry = entries.get(name) if isinstance(entries, dict) else None
    value = entry.get(field) if isinstance(entry, dict) else None
    return value if isinstance(value, str) else None


def result_owned(out_dir, name=None):
    """Names of the files a navigate wrote for result ``name`` in out_dir: those its manifest
    lists, and the manifest; none without a readable manifest."""
    manifest = result_paths(out_dir, name)["manifest"]
    if manifest.is_symlink() or not manifest.is_file():
        return set()
    try:
        document = tables.read_json(manifest)
    except InputError:
        return set()
    listed = document.get("files") if isinstance(document, dict) else None
    if not isinstance(listed, dict):
        return set()
    return {n for n in listed if isinstance(n, str)} | {manifest.name}


def refuse_foreign(paths, own, force):
    """The output rule of files.outputs beside a run's log: a command replaces only what it
    wrote itself. InputError naming the ``paths`` (to be written, or removed as stale) that are
    there but not among ``own`` (the names its records list: run.json's entry, a result's
    manifest), unless ``force``."""
    if force:
        return
    foreign = [Path(p) for p in paths if Path(p).name not in own]
    foreign = sorted(p for p in foreign if p.exists() or p.is_symlink())
    if not foreign:
        return
    shown = ", ".join(p.name for p in foreign[:SHOWN_FOREIGN])
    if len(foreign) > SHOWN_FOREIGN:
        shown += f" and {len(foreign) - SHOWN_FOREIGN} more"
    them = "it" if len(foreign) == 1 else "them"
    raise InputError(
        foreign[0].parent,
        f"holds {shown}, not written by this command, which would replace {them}: move {them} "
        f"away, give another {named('name')}, or replace {them} with {named('force')}",
    )


def digest(data):
    """The first DIGEST_CHARS hex digits of the SHA-256 of ``data`` (bytes)."""
    return hashlib.sha256(data).hexdigest()[:DIGEST_CHARS]


def file_digest(path):
    """``digest`` of a file's bytes, read in chunks."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            while chunk := f.read(1 << 24):
                h.update(chunk)
    except OSError as exc:
        raise open_error(path, exc) from None
    return h.hexdigest()[:DIGEST_CHARS]


def flight_id(run_dir, settings=None):
    """The identity of a run's flight: run.json's ``flight_id`` (the digest of its truth.csv,
    written with the run), else the digest of truth.csv, else of imu.txt. ``settings``: the
    run.json already read (None reads it)."""
    run_dir = Path(run_dir)
    settings = read_settings(run_dir) if settings is None else settings
    if isinstance(settings.get("flight_id"), str):
        return settings["flight_id"]
    for name in (TRUTH_NAME, IMU_NAME):
        if (run_dir / name).is_file():
            return file_digest(run_dir / name)
    return None


def manifest_bytes(listed, identity):
    """The manifest of a result set: {**identity, "files": {name: {"bytes", "sha256"}}} from
    the {path: (bytes, sha256 hex)} of its files (atomic.write_files' ``manifest``)."""
    files = {
        Path(p).name: {"bytes": n, "sha256": sha[:DIGEST_CHARS]} for p, (n, sha) in listed.items()
    }
    return tables.json_bytes({**identity, "files": files})


def check_result(nav_path):
    """InputError unless the result set of a navigation file is whole: every file its manifest
    lists has the digest the manifest records. Returns the manifest, or None for a file
    without one (written by hand or by an older version; it is read as it is)."""
    nav_path = Path(nav_path)
    manifest = result_paths(nav_path.parent, result_name_of(nav_path))["manifest"]
    advice = "the result set is incomplete or mixed (an interrupted navigate?); run navigate again"
    if not manifest.is_file():
        return None
    document = tables.read_json(manifest)
    listed = document.get("files")
    if not isinstance(listed, dict) or nav_path.name not in listed:
        raise InputError(nav_path, f"is not listed in its manifest {manifest.name}: {advice}")
    for name, entry in listed.items():
        path = nav_path.parent / name
        if (
            not path.is_file()
            or not isinstance(entry, dict)
            or file_digest(path) != entry.get("sha256")
        ):
            raise InputError(path, f"does not match its manifest {manifest.name}: {advice}")
    return document


def result_name_of(nav_path):
    """The result name of a navigation file: NAME for nav-NAME.csv and nav-NAME-smoothed.csv,
    None for nav.csv and nav-smoothed.csv (the inverse of result_paths); a file of another name
    is its own stem."""
    stem = Path(nav_path).stem
    if stem.startswith("nav") and stem.endswith(SMOOTHED):
        stem = stem.removesuffix(SMOOTHED)
    if stem == "nav":
        return None
    return stem[len("nav-") :] if stem.startswith("nav-") else stem


def is_run_dir(path):
    """True for a folder a new run may replace: an earlier run (imu.txt or run.json) or empty."""
    path = Path(path)
    return path.is_dir() and (
        (path / IMU_NAME).exists() or (path / SETTINGS_NAME).exists() or not any(path.iterdir())
    )


def check_run_target(path):
    """InputError unless ``path`` is free or a run directory that a new run may replace."""
    path = Path(path)
    if path.exists() and not is_run_dir(path):
        raise InputError(
            path,
            f"exists and is not a run directory (no {IMU_NAME} or {SETTINGS_NAME}); "
            f"remove it or write elsewhere with {named('out')}",
        )


def latest_run(runs_dir=RUNS_DIR):
    """The most recently written run directory under ``runs_dir`` (one holding imu.txt; hidden
    folders, such as a killed writer's temporaries, are not runs)."""
    atomic.clean_leftovers(runs_dir)
    candidates = [
        p.parent for p in Path(runs_dir).glob(f"*/{IMU_NAME}") if not p.parent.name.startswith(".")
    ]
    if not candidates:
        raise InputError(
            runs_dir, f"no run directory with {IMU_NAME} here; fly a scenario first or give a PATH"
        )
    return max(candidates, key=lambda p: ((p / IMU_NAME).stat().st_mtime_ns, str(p)))


def setting(settings, path, *keys, low=-np.inf, high=np.inf, unit="", why=""):
    """The number at the dotted key ``keys`` of run.json ``settings`` (read from ``path``)."""
    value = settings
    for key in keys:
        if not isinstance(value, dict) or key not in value:
            raise InputError(path, f"missing key {'.'.join(keys)}")
        value = value[key]
    if not checks.is_real(value):
        raise InputError(
            path, f"key {'.'.join(keys)} should be a number, found {checks.shown(value)}"
        )
    return checks.number(value, path, f"key {'.'.join(keys)}", unit, low, high, why)


def rate_hz_of(settings, settings_path):
    """The log's rate from run.json (imu.rate_hz), IMU_RATE_HZ when absent; positive, finite."""
    if "imu" not in settings:
        return IMU_RATE_HZ
    rate_hz = setting(settings, settings_path, "imu", "rate_hz", unit="Hz")
    if not rate_hz > 0.0:
        raise InputError(
            settings_path, f"key imu.rate_hz should be a positive rate in Hz, found {rate_hz}"
        )
    return rate_hz


def increments_in(settings):
    """run.json's imu.increments as written (nav.precise.INCREMENTS names them); "integrating"
    (a real IMU's) where it does not say."""
    imu = (settings or {}).get("imu")
    return imu.get("increments", "integrating") if isinstance(imu, dict) else "integrating"


def read_settings(run_dir):
    """run.json of a run directory, its keys' types checked (run_json.check_settings); {}
    when there is none."""
    path = Path(run_dir) / SETTINGS_NAME
    if not path.exists() and not path.is_symlink():
        return {}
    return run_json.check_settings(tables.read_json(path), path)


def versions(**more):
    """The versions run.json records: the package's, numpy's, Python's and ``more``."""
    return {
        "ins_sim": __version__,
        **more,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }


RUN_FILES = (IMU_NAME, TRUTH_NAME, SETTINGS_NAME)


def is_run_file(name):
    """True for a file a run directory is made of (its log, truth, settings, imu-NAME.txt,
    gnss-NAME.csv)."""
    return (
        name in RUN_FILES
        or (name.startswith("imu-") and name.endswith(".txt"))
        or name == gnss_file_name(GNSS_NAME)
        or (name.startswith("gnss-") and name.endswith(".csv"))
    )


def results_in(run_dir):
    """Names of what a run directory holds besides the run itself (results made from it),
    sorted; temporaries excluded."""
    return sorted(
        p.name
        for p in Path(run_dir).iterdir()
        if not is_run_file(p.name) and not atomic.is_temporary(p)
    )


LATER = (("sensor_errors", "imu"), ("gnss", "file"))
"""run.json's entries that commands after the flight add (corrupt, gnss), each with the field
naming the run file it wrote."""


def _same_run(run_dir, files):
    """True if ``run_dir`` holds the run files ``files`` ({name: bytes}) as they are, besides
    what later commands added to it: the logs and fixes of sensor_errors.NAME and gnss.NAME
    entries the flight does not have, and those entries in run.json (compared without its
    versions)."""
    present = {p.name for p in run_dir.iterdir() if is_run_file(p.name)}
    if not set(files) <= present:
        return False
    old = tables.read_json(run_dir / SETTINGS_NAME)
    new = json.loads(files[SETTINGS_NAME])
    added = set()
    for record in (old, new):
        record.pop("versions", None)
    for key, field in LATER:
        mine = new.get(key) or {}
        theirs = old.get(key) if isinstance(old.get(key), dict) else {}
        if any(theirs.get(name) != entry for name, entry in mine.items()):
            return False
        added |= {recorded_file(old, key, name, field) for name in theirs if name not in mine}
        if key in new:
            old[key] = new[key]
        else:
            old.pop(key, None)
    if old != new or present - set(files) - added:
        return False
    return all(
        (run_dir / name).read_bytes() == data
        for name, data in files.items()
        if name != SETTINGS_NAME
    )


def write_run(out_dir, log, truth, settings, extra_logs=(), force=False, extra_files=None):
    """Write a run directory whole or not at all: imu.txt (the ImuLog ``log``), truth.csv (the
    DataFrame ``truth``), run.json (``settings`` with the flight's identity ``flight_id``
    added), the (file name, ImuLog) ``extra_logs`` and the {file name: bytes} ``extra_files``
    (a scenario's GNSS fixes).

    A folder that already holds these very bytes, beside what later commands added to it
    (corrupt's logs, gnss's fixes: _same_run), is left as it is, results and all (returns
    False). A run directory holding results (results_in) is replaced only with ``force``;
    a folder that is not a run directory never. Returns True when the run was written.
    """
    out_dir = Path(out_dir)
    files = {
        IMU_NAME: imu_log.format_log(log),
        TRUTH_NAME: tables.format_csv(truth, TRUTH_DECIMALS),
    }
    files.update((name, imu_log.format_log(extra)) for name, extra in extra_logs)
    files.update(extra_files or {})
    files[SETTINGS_NAME] = tables.json_bytes({**settings, "flight_id": digest(files[TRUTH_NAME])})
    check_run_target(out_dir)
    atomic.clean_leftovers(out_dir.parent)
    if out_dir.is_dir():
        atomic.clean_leftovers(out_dir)
        if _same_run(out_dir, files):
            return False
        found = results_in(out_dir)
        if found and not force:
            shown = ", ".join(found[:6]) + (f" and {len(found) - 6} more" if len(found) > 6 else "")
            raise InputError(
                out_dir,
                f"holds results made from its flight ({shown}); fly into another folder with "
                f"{named('out')}, or replace the run and its results with {named('force')}",
            )
    with atomic.directory(out_dir, replaceable=is_run_dir) as tmp:
        atomic.write_files({tmp / name: data for name, data in files.items()})
    return True
