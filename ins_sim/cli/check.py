"""``ins-sim check``: a trajectory checked against its hand-out before handing it in, no truth
needed (app.check)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s handout mine.txt            # format, sample times, start point, coverage
  %(prog)s handout mine.txt && echo ready to hand in
  %(prog)s runs/takeoff mine.txt       # a run directory serves as well

exit status: 0 ready to hand in, 1 a check failed (the lines say which), 2 the file cannot be
read as the grader reads it (one line naming the file and line)
"""


def configure(p):
    p.add_argument(
        "handout", type=Path, metavar="HANDOUT", help="the hand-out folder (imu.txt, start.txt)"
    )
    p.add_argument("trajectory", type=Path, metavar="TRAJECTORY", help="the file to hand in")
    p.add_argument(
        flag("criteria"),
        type=Path,
        help="criteria file whose coverage to check (default: the packaged criteria.yaml)",
    )


def run(args):
    from ins_sim.app import check

    return check.run(args.handout, args.trajectory, criteria=args.criteria)
