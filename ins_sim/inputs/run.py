"""A run's input for navigation (docs/formats.md): the log, its truth and run.json found from
a run directory or a bare IMU log, the start point and alignment time taken from run.json or
given over it, and the log and truth read and checked against each other.

Every path to the navigator that starts from files goes through ``resolve`` and ``read``:
``navigate``, the grader's reference solutions, the flight studies and the budget, the Monte
Carlo and the Allan deviation.
"""

from dataclasses import dataclass
from pathlib import Path

from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import checks, imu_log, start_file, tables
from ins_sim.files.bounded import give_back_memory
from ins_sim.files.runs import (
    IMU_NAME,
    SETTINGS_NAME,
    TRUTH_NAME,
    file_digest,
    flight_id,
    increments_in,
    latest_run,
    rate_hz_of,
    read_settings,
    setting,
)
from ins_sim.nav.navigator import navigate
from ins_sim.nav.precise import INCREMENTS
from ins_sim.nav.start import ALIGN_LIMITS_S, DEFAULT_ALIGN_S, START_LIMITS, StartPoint
from ins_sim.scoring.consistency import check_truth
from ins_sim.sensors import altimeter

TRUTH_EXTRAS = ("phase",)
"""The columns of truth.csv besides tables.NAV_COLUMNS that scoring and the report use (the
flight's phases); the others are not read."""


@dataclass(frozen=True)
class NavigateInput:
    """What a navigation works on: the log, its truth (None without), its run.json settings,
    where the results go, the start point, the alignment time (s), the log's rate (Hz), its
    flight's identity (files.runs.flight_id) and what its samples are (run.json
    imu.increments, a name of nav.precise.INCREMENTS)."""

    imu_path: Path
    truth_path: Path | None
    settings: dict
    out_dir: Path
    start: StartPoint
    align_s: float
    rate_hz: float
    flight_id: str | None = None
    increments: str = "integrating"
    run_dir: Path | None = None
    """The run directory whose run.json ``settings`` are (None for a bare log)."""


def _start(given, settings, settings_path, imu_path):
    """The start point from the parameters ``given`` over run.json, each value checked."""
    start = {}
    for key, value in given.items():
        unit, low, high, why = START_LIMITS[key]
        if value is not None:
            start[key] = checks.number(value, Parameter(key), None, unit, low, high, why)
        elif "start" in settings:
            start[key] = setting(
                settings, settings_path, "start", key, unit=unit, low=low, high=high, why=why
            )
        else:
            where = f"{settings_path} has no start" if settings else "no run.json beside the log"
            raise InputError(imu_path, f"{where}: give the start point with {named(key)}")
    return StartPoint(**start)


def _check_log_of_run(imu_path, run_dir, own_id):
    """InputError unless a log given by ``imu`` is inside the run or of the same flight
    (``own_id``, the run's flight_id)."""
    if imu_path.resolve().parent == run_dir.resolve():
        return
    other = flight_id(imu_path.parent) if (imu_path.parent / SETTINGS_NAME).is_file() else None
    if other is None or other != own_id:
        raise InputError(
            imu_path,
            "is not a log of this run's flight (it lies outside the run, and no run.json of the "
            f"same flight lies beside it); give a log of the run, e.g. {named('imu')} "
            "imu-NAME.txt",
        )


def _check_out_dir(out_dir, own_id):
    """InputError if ``out_dir`` holds a run or results of another flight than ``own_id``."""
    if not out_dir.is_dir():
        return
    ids = set()
    if (out_dir / SETTINGS_NAME).is_file() or (out_dir / TRUTH_NAME).is_file():
        ids.add(flight_id(out_dir))
    for manifest in out_dir.glob("result*.json"):
        found = tables.read_json(manifest).get("flight_id")
        if isinstance(found, str):
            ids.add(found)
    ids.discard(None)
    if ids and ids != {own_id}:
        raise InputError(
            out_dir,
            "belongs to another flight (its run or results are of another flight than the log "
            f"navigated); write the results elsewhere with {named('out')}",
        )


def increments_of(settings, settings_path):
    """What the log's samples are (nav.precise.INCREMENTS) by run.json's imu.increments
    (files.runs.increments_in), checked."""
    increments = increments_in(settings)
    if increments not in INCREMENTS:
        raise InputError(
            settings_path,
            f"key imu.increments: {checks.shown(increments)} is not one of {', '.join(INCREMENTS)}",
        )
    return increments


def resolve(path=None, imu=None, lat_deg=None, lon_deg=None, alt_m=None, align_s=None, out=None):
    """Find the log, truth and settings of a navigation; the parameters override run.json.

    Parameters
    ----------
    path : str, Path or None
        A run directory (imu.txt, run.json, truth.csv), a hand-out folder (imu.txt and
        start.txt, files.start_file, read where there is no run.json) or a bare IMU log; None:
        the newest run under runs/ (files.runs.latest_run).
    imu : str or None
        The log's file name inside the run directory (default imu.txt).
    lat_deg, lon_deg, alt_m, align_s : float or None
        The start point (deg, deg, m above the ellipsoid) and the alignment time (s) over
        run.json's (required for a bare log, whose alignment time defaults to 180 s).
    out : str, Path or None
        The folder of the results (default: the run directory).

    Every value is checked (nav.start.START_LIMITS, ALIGN_LIMITS_S, run.json imu.increments),
    an InputError naming its parameter or its key of run.json; a log given by ``imu`` must be
    of the run's flight, and ``out`` may not name a folder of another flight.

    Returns
    -------
    NavigateInput
    """
    path = latest_run() if path is None else Path(path)
    if path.is_dir():
        run_dir = path
        imu_path = run_dir / (imu or IMU_NAME)
        settings_path = run_dir / SETTINGS_NAME
        settings = read_settings(run_dir)
        truth_path = run_dir / TRUTH_NAME
        if not settings and (run_dir / start_file.START_NAME).is_file():
            settings_path = run_dir / start_file.START_NAME
            limits = {**START_LIMITS, "align_s": ("s", *ALIGN_LIMITS_S, "")}
            settings = start_file.as_settings(start_file.read_start(settings_path, limits))
    elif path.is_file():
        run_dir = path.parent
        imu_path = path
        settings_path = path
        settings = {}
        truth_path = None
    else:
        raise InputError(path, "no such run directory or IMU log")
    if not imu_path.is_file():
        raise InputError(imu_path, "no such IMU log")
    own_id = flight_id(run_dir, settings) if path.is_dir() else file_digest(imu_path)
    if path.is_dir() and imu is not None:
        _check_log_of_run(imu_path, run_dir, own_id)
    start = _start(
        {"lat_deg": lat_deg, "lon_deg": lon_deg, "alt_m": alt_m}, settings, settings_path, imu_path
    )
    low, high = ALIGN_LIMITS_S
    if align_s is not None:
        align_s = checks.number(align_s, Parameter("align_s"), None, "s", low, high)
    elif "align_s" in settings:
        align_s = setting(settings, settings_path, "align_s", unit="s", low=low, high=high)
    else:
        align_s = DEFAULT_ALIGN_S
    out_dir = Path(out) if out is not None else run_dir
    if out_dir.resolve() != run_dir.resolve():
        _check_out_dir(out_dir, own_id)
    return NavigateInput(
        imu_path=imu_path,
        truth_path=truth_path if truth_path is not None and truth_path.is_file() else None,
        settings=settings,
        out_dir=out_dir,
        start=start,
        align_s=float(align_s),
        rate_hz=rate_hz_of(settings, settings_path),
        flight_id=own_id,
        increments=increments_of(settings, settings_path),
        run_dir=run_dir if path.is_dir() else None,
    )


def read(inp, truth_extra=TRUTH_EXTRAS, truth=None):
    """(log, truth) of a NavigateInput: the IMU log (files.imu_log.ImuLog) and the truth table
    (tables.NAV_COLUMNS and the columns ``truth_extra``, all of them for None; None without
    truth; ``truth`` when given is the table of inp.truth_path already read, e.g. for the
    variants of a class that share a flight), the truth checked to be the log's own
    (scoring.consistency.check_truth: start point, first time, no shift by whole samples)."""
    log = imu_log.read_log(inp.imu_path, rate_hz=inp.rate_hz)
    if inp.truth_path is None:
        return log, None
    if truth is None:
        truth = tables.read_csv(inp.truth_path, extra=truth_extra)
    check_truth(truth, log, inp.settings, inp.truth_path, inp.truth_path.parent / SETTINGS_NAME)
    give_back_memory()
    return log, truth


def altimeter_heights(inp, log, truth, config):
    """The altimeter heights (n,) at the log's samples that the baro mode of ``config`` (a
    nav.config.NavigatorConfig) mixes in, from the truth (sensors.altimeter.altimeter_m with
    config.altimeter); None for the free channel. InputError when there is no truth."""
    if not config.aided:
        return None
    if truth is None:
        raise InputError(
            inp.imu_path,
            f"vertical mode {config.vertical.label} makes its altimeter from truth.csv, and "
            "there is none beside the log",
        )
    return altimeter.altimeter_m(truth, log.t_s, config.altimeter, where=inp.truth_path)


def navigate_run(inp, log, truth, config, altimeter_m=None):
    """nav.navigator.navigate of ``log`` (the input's own, read by ``read``, or one made from
    it) with what the input fixes: the start point, the alignment time (unless ``config``
    gives one), the rate, the file names of messages, the truth (for init truth), the
    increments of run.json, and the baro modes' altimeter (``altimeter_m``, default
    altimeter_heights from the truth)."""
    if config.align_s is None:
        config = config.with_align_s(inp.align_s)
    if altimeter_m is None:
        altimeter_m = altimeter_heights(inp, log, truth, config)
    return navigate(
        log,
        inp.start,
        config,
        rate_hz=inp.rate_hz,
        where=inp.imu_path,
        altimeter_m=altimeter_m,
        truth=truth,
        truth_where=inp.truth_path,
        increments=inp.increments,
    )
