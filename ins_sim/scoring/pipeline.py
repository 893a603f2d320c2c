"""What ``navigate`` does with a run before anything is written: read its log (and truth),
build the altimeter of the baro modes, navigate, and score the result against truth."""

from dataclasses import replace

from ins_sim.exceptions import InputError
from ins_sim.files import checks, imu_log, runs, tables
from ins_sim.files.bounded import give_back_memory
from ins_sim.nav.navigator import navigate
from ins_sim.nav.precise import INCREMENTS
from ins_sim.scoring.consistency import check_truth
from ins_sim.scoring.nav_errors import score
from ins_sim.sensors.altimeter import Altimeter, altimeter_m

TRUTH_EXTRAS = ("phase",)
"""The columns of truth.csv besides tables.NAV_COLUMNS that scoring and the report use (the
flight's phases); the others are not read."""


def navigate_run(inp, method="manual", gravity="manual", vertical="free", altimeter=None, **more):
    """Navigate a resolved input (files.runs.NavigateInput); return (Navigation, truth
    DataFrame or None). The truth is checked against the log and run.json first
    (consistency.check_truth); the baro vertical modes build their altimeter (default: the
    true height) from it; ``more`` goes to nav.navigator.navigate (init)."""
    altimeter = altimeter or Altimeter()
    increments_of(inp)  # a bad run.json key is named before the log is read
    log = imu_log.read_log(inp.imu_path, rate_hz=inp.rate_hz)
    truth = None
    if inp.truth_path is not None:
        truth = tables.read_csv(inp.truth_path, extra=TRUTH_EXTRAS)
        check_truth(
            truth, log, inp.settings, inp.truth_path, inp.truth_path.parent / runs.SETTINGS_NAME
        )
        give_back_memory()
    heights = None
    if vertical != "free":
        if truth is None:
            raise InputError(
                inp.imu_path,
                f"vertical mode {vertical} makes its altimeter from truth.csv, and there is none "
                "beside the log",
            )
        heights = altimeter_m(truth, log.t_s, altimeter, where=inp.truth_path)
    result = navigate_log(
        inp,
        log,
        truth,
        method=method,
        gravity=gravity,
        vertical=vertical,
        altimeter_m=heights,
        baro_time_s=altimeter.time_s,
        **more,
    )
    return result, truth


def navigate_log(inp, log, truth, **options):
    """nav.navigator.navigate of ``log`` (the input's own, or one made from it) with what the
    resolved input fixes: start point, alignment time, rate, the file names of messages, the
    truth (for --init truth) and the increments of run.json; ``options`` are the rest."""
    return navigate(
        log,
        inp.start,
        inp.align_s,
        rate_hz=inp.rate_hz,
        where=inp.imu_path,
        truth=truth,
        truth_where=inp.truth_path,
        increments=increments_of(inp),
        **options,
    )


def increments_in(settings):
    """run.json's imu.increments as written; "integrating" (a real IMU's) where it does not
    say."""
    imu = (settings or {}).get("imu")
    return imu.get("increments", "integrating") if isinstance(imu, dict) else "integrating"


def increments_of(inp):
    """What the log's samples are (nav.precise.INCREMENTS) by run.json's imu.increments
    (increments_in), checked."""
    increments = increments_in(inp.settings)
    if increments not in INCREMENTS:
        raise InputError(
            inp.imu_path.parent / runs.SETTINGS_NAME,
            f"key imu.increments: {checks.shown(increments)} is not one of {', '.join(INCREMENTS)}",
        )
    return increments


REPORTED_TRUTH = ("t_s", "lat_deg", "lon_deg", "alt_m", "phase")
"""The truth columns the report draws (track, altitude, phases); once the errors are
computed, the scored truth rows keep only these, so that the rest can be freed."""


def score_run(inp, result, truth):
    """The result scored against the run's truth (nav_errors.score), or None without truth;
    its truth rows keep REPORTED_TRUTH only."""
    if truth is None:
        return None
    scored = score(truth, result.frame, inp.truth_path)
    kept = [c for c in REPORTED_TRUTH if c in scored.truth_rows.columns]
    return replace(scored, truth_rows=scored.truth_rows[kept])


def navigation_settings(inp, result, name, altimeter=None):
    """What summary.json and the report record of the navigator's settings: method, gravity,
    alignment, vertical mode (and, for the baro modes, the altimeter), name and log."""
    settings = {
        "method": result.method,
        "gravity": result.gravity,
        "align_s": result.align_s,
        "vertical": result.vertical,
        "init": result.init,
        "name": name,
        "imu": inp.imu_path.name,
    }
    if result.vertical != "free":
        settings["altimeter"] = (altimeter or Altimeter()).settings()
    return settings
