"""``gnss RUN [--name NAME]``: GNSS fixes made from a run's flight (flight.gnss), written as
``gnss-NAME.csv`` beside its log and recorded in run.json under ``gnss.NAME``."""

from pathlib import Path

from ins_sim.app.outcome import Outcome
from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import checks, imu_log, runs, tables
from ins_sim.flight.gnss import DECIMALS, simulate
from ins_sim.sensors.gnss import GnssSettings, record


def write_gnss(run_dir, settings, seed=0, name=runs.GNSS_NAME, force=False):
    """Write gnss-NAME.csv of the run ``run_dir`` (its truth.csv and ideal imu.txt) with the
    receiver's GnssSettings ``settings`` drawn from ``seed``, and record it in run.json under
    gnss.NAME; the fixes first, then run.json, each atomically, nothing written when the run
    is unreadable. A gnss-NAME.csv run.json does not record as this command's is replaced only
    with ``force`` (files.runs.refuse_foreign). Returns (the path written, the fixes)."""
    run_dir = Path(run_dir)
    checks.check_name(name, Parameter("name"), "GNSS name")
    seed = checks.check_seed(seed, Parameter("seed"))
    for file_name in (runs.IMU_NAME, runs.TRUTH_NAME):
        if not (run_dir / file_name).is_file():
            raise InputError(run_dir, f"no {file_name}: GNSS fixes are made from a run's flight")
    settings_path = run_dir / runs.SETTINGS_NAME
    run_settings = runs.read_settings(run_dir)
    recorded = run_settings.get("gnss")
    if recorded is not None and not isinstance(recorded, dict):
        raise InputError(
            settings_path,
            f"key gnss should be a mapping of named settings, found {checks.shown(recorded)}",
        )
    out_path = run_dir / runs.gnss_file_name(name)
    own = runs.recorded_file(run_settings, "gnss", name, "file")
    runs.refuse_foreign([out_path], {own}, force)
    log = imu_log.read_log(
        run_dir / runs.IMU_NAME, rate_hz=runs.rate_hz_of(run_settings, settings_path)
    )
    truth = tables.read_csv(run_dir / runs.TRUTH_NAME, extra=())
    fixes = simulate(truth, log, settings, seed, where=run_dir / runs.TRUTH_NAME)
    tables.write_csv(out_path, fixes, DECIMALS)
    run_settings["gnss"] = {**(recorded or {}), name: record(settings, seed, out_path.name)}
    tables.write_json(settings_path, run_settings)
    return out_path, fixes


def run(run_dir=None, *, name=runs.GNSS_NAME, settings=None, seed=0, force=False):
    """The ``gnss`` command: write_gnss on the run (default: the newest) and say what it
    wrote and how to navigate with it."""
    run_dir = runs.latest_run() if run_dir is None else Path(run_dir)
    settings = settings or GnssSettings()
    out_path, fixes = write_gnss(run_dir, settings, seed, name, force)
    span_s = float(fixes["t_s"].iloc[-1] - fixes["t_s"].iloc[0])
    return Outcome(
        [
            f"wrote {out_path}: {len(fixes)} fixes over {span_s:.1f} s at {settings.rate_hz:g} "
            f"Hz (seed {seed}); recorded in {run_dir / runs.SETTINGS_NAME}",
        ],
        [out_path],
    )
