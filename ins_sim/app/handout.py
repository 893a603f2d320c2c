"""``handout``: what a student receives of a flight, the log, the start point and the task
(practicum.handout)."""

from ins_sim.app.outcome import Outcome
from ins_sim.practicum.handout import write_handout


def run(run_dir, *, out, imu=None):
    """Write the hand-out of the run ``run_dir`` (its log ``imu``: imu-NAME.txt handed out as
    imu.txt; default imu.txt) into the folder ``out``."""
    written = write_handout(run_dir, out, imu=imu)
    return Outcome(
        [
            f"wrote {out}: {', '.join(p.name for p in written)} (the log, the start point and "
            "the task; nothing of the flight itself)"
        ],
        written,
    )
