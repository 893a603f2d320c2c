"""``corrupt``: a run's ideal log with sensor errors put in, written as ``imu-NAME.txt`` beside
it and recorded in run.json (sensors.corrupt)."""

from pathlib import Path

from ins_sim.app.outcome import Outcome
from ins_sim.exceptions import Parameter, named
from ins_sim.files import checks, runs
from ins_sim.sensors.corrupt import corrupt_run


def run(run_dir=None, *, errors, seed=0, name=None, preset=None, force=False):
    """Corrupt the run's log (default: the newest run) with the SensorErrors ``errors`` drawn
    from ``seed``; ``name`` (default: the preset, else custom) names imu-NAME.txt."""
    seed = checks.check_seed(seed, Parameter("seed"))
    run_dir = runs.latest_run() if run_dir is None else Path(run_dir)
    name = name if name is not None else preset or "custom"
    out_path = corrupt_run(run_dir, errors, seed, name, preset=preset, force=force)
    return Outcome(
        [
            f"wrote {out_path} (sensor errors {name!r}, seed {seed}); recorded in "
            f"{run_dir / runs.SETTINGS_NAME}",
            f"navigate it with: python -m ins_sim navigate {run_dir} {named('imu')} "
            f"{out_path.name}",
        ],
        [out_path],
    )
