"""``study NAME [RUN]``: one of the manual's study tasks (section 4.3, ins_sim.studies), its
table printed and its table, figure and page written."""

import importlib
from pathlib import Path

from ins_sim.app.outcome import Outcome
from ins_sim.exceptions import InputError, Parameter
from ins_sim.studies import STUDIES, USE_A_FLIGHT, common

DEFAULT_OUT = Path("docs/studies")


def run(name, run_dir=None, *, preset=None, imu=None, gnss=None, out=DEFAULT_OUT):
    """Run the study ``name`` (a name of studies.STUDIES) on ``run_dir`` where it studies a
    flight (studies.USE_A_FLIGHT), with the sensor ``preset`` of the budget, the corrupted
    log ``imu`` and the GNSS settings ``gnss`` of the outage study; write NAME.csv, NAME.png
    and NAME.md into ``out``."""
    if name not in STUDIES:
        raise InputError(
            Parameter("name"), f"unknown study {name!r}; expected one of {', '.join(STUDIES)}"
        )
    if run_dir is not None and name not in USE_A_FLIGHT:
        raise InputError(
            run_dir,
            f"study {name} works at rest and takes no run; "
            f"only {', '.join(USE_A_FLIGHT)} study a flight",
        )
    if preset is not None and name != "budget":
        raise InputError(
            Parameter("preset"), f"study {name} takes no sensor preset; study budget does"
        )
    given = {key: value for key, value in (("imu", imu), ("gnss", gnss)) if value is not None}
    if given and name != "outage":
        raise InputError(
            Parameter(next(iter(given))), f"study {name} takes no log or GNSS; study outage does"
        )
    module = importlib.import_module(f"ins_sim.studies.{name}")
    result = module.run(run_dir, **({} if preset is None else {"preset": preset}), **given)
    written = common.write(result, Path(out))
    lines = [result.table.to_string(index=False), *(f"wrote {path}" for path in written)]
    return Outcome(lines, written)
