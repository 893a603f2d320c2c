"""Logs with sensor errors beside a run's ideal log: ``imu-NAME.txt``, its settings recorded in
run.json under ``sensor_errors.NAME`` (docs/formats.md)."""

from pathlib import Path

from ins_sim.exceptions import InputError, Parameter
from ins_sim.files import checks, imu_log, runs, tables
from ins_sim.sensors.error_model import corrupt_log, record


def named_logs(log, named_errors, seed):
    """[(name, ImuLog, run.json entry)] of the ideal ImuLog ``log`` with each of the
    (name, SensorErrors, preset or None) ``named_errors``, all drawn with ``seed``."""
    out = []
    for name, errors, preset in named_errors:
        out.append(
            (
                name,
                corrupt_log(log, errors, seed),
                record(errors, seed, runs.corrupted_name(name), preset),
            )
        )
    return out


def corrupt_run(run_dir, errors, seed, name, preset=None, force=False):
    """Write ``imu-NAME.txt`` beside a run's ``imu.txt``: its log with SensorErrors ``errors``
    (error_model.corrupt_log with ``seed``), and record them in run.json under
    sensor_errors.NAME. Returns the path of the new log. Both files are written atomically,
    the log first; nothing is written when the run, its log or its run.json is unreadable. An
    imu-NAME.txt run.json does not record as made here is replaced only with ``force``."""
    run_dir = Path(run_dir)
    checks.check_name(name, Parameter("name"), "sensor-error name")
    if not (run_dir / runs.IMU_NAME).is_file():
        raise InputError(run_dir, f"no run directory with {runs.IMU_NAME} here")
    settings_path = run_dir / runs.SETTINGS_NAME
    settings = runs.read_settings(run_dir)
    rate_hz = runs.rate_hz_of(settings, settings_path)
    recorded = settings.get("sensor_errors")
    if recorded is not None and not isinstance(recorded, dict):
        raise InputError(
            settings_path,
            "key sensor_errors should be a mapping of named settings, found "
            f"{checks.shown(recorded)}",
        )
    out_path = run_dir / runs.corrupted_name(name)
    runs.refuse_foreign(
        [out_path], {runs.recorded_file(settings, "sensor_errors", name, "imu")}, force
    )
    log = imu_log.read_log(run_dir / runs.IMU_NAME, rate_hz=rate_hz)
    corrupted = corrupt_log(log, errors, seed, where=run_dir / runs.IMU_NAME)
    beyond = imu_log.beyond_range(corrupted.omega_dps, corrupted.f_mps2)
    if beyond is not None:
        k, problem = beyond
        raise InputError(
            "sensor errors",
            f"at t = {corrupted.t_s[k]:.2f} s the corrupted log's {problem}; nothing written, "
            "as no command could read such a log: give smaller errors",
        )
    imu_log.write_log(out_path, corrupted)
    settings["sensor_errors"] = {
        **(recorded or {}),
        name: record(errors, seed, out_path.name, preset),
    }
    tables.write_json(settings_path, settings)
    return out_path
