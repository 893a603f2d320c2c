"""``handout``: what a student receives of a flight, the log, the start point and the task
(practicum.handout), written into its folder by the rule of output folders (files.outputs)."""

from ins_sim.app.outcome import Outcome, kept_lines
from ins_sim.practicum.handout import write_handout


def run(run_dir, *, out, imu=None, force=False):
    """Write the hand-out of the run ``run_dir`` (its log ``imu``: imu-NAME.txt handed out as
    imu.txt; default imu.txt) into the folder ``out``; ``force`` replaces files of someone
    else's where the hand-out's go."""
    written, kept = write_handout(run_dir, out, imu=imu, force=force)
    return Outcome(
        [
            f"wrote {out}: {', '.join(p.name for p in written)} (the log, the start point and "
            "the task; nothing of the flight itself)",
            *kept_lines(out, kept),
        ],
        written,
    )
