"""``check``: what a student can check of a trajectory before handing it in, from the hand-out
alone (practicum.check): exit 0 when ready, 1 when a check fails, 2 for a file the grader
could not read."""

from ins_sim.app.outcome import Outcome, Status
from ins_sim.practicum.check import check_handin


def run(handout_dir, trajectory, *, criteria=None):
    """Check the trajectory file ``trajectory`` against the hand-out folder ``handout_dir``
    (its imu.txt and start.txt), with the coverage of the criteria file ``criteria``."""
    ready, lines = check_handin(handout_dir, trajectory, criteria=criteria)
    return Outcome(lines, status=Status.OK if ready else Status.NOT_READY)
