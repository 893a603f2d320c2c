"""``ins-sim grade``: a student's trajectory, or a class's submissions (app.grade)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/takeoff ivanov.txt --imu tactical     # the criteria, PASS or FAIL
  %(prog)s runs/takeoff ivanov.txt --force            # grade again over ivanov-grade/
  %(prog)s class submissions                          # every student's file, one table
"""


def configure(p):
    p.add_argument(
        "first", type=Path, metavar="RUN_OR_CLASS", help="run directory, or a class folder"
    )
    p.add_argument(
        "second",
        type=Path,
        metavar="TRAJECTORY_OR_SUBMISSIONS",
        help="the student's trajectory file, or the folder of a class's submissions",
    )
    p.add_argument(
        flag("imu"),
        metavar="NAME",
        help="the log the student was given: imu-NAME.txt (default imu.txt)",
    )
    p.add_argument(
        flag("criteria"),
        type=Path,
        help="grading criteria, YAML (default: the packaged criteria.yaml)",
    )
    p.add_argument(
        flag("out"),
        type=Path,
        help="folder to write (default: STEM-grade beside the trajectory; grades/ in the class "
        "folder)",
    )
    from ins_sim.cli.options import add_force

    add_force(p, "the grades (an earlier grade is never replaced without it)")


def run(args):
    from ins_sim.app import grade

    return grade.run(
        args.first,
        args.second,
        imu=args.imu,
        criteria=args.criteria,
        out=args.out,
        force=args.force,
    )
