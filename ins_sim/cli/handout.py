"""``ins-sim handout``: what a student receives (app.handout)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/takeoff --out handout
  %(prog)s runs/takeoff --out handout --imu tactical     # imu-tactical.txt as imu.txt
"""


def configure(p):
    p.add_argument("run_dir", type=Path, metavar="RUN", help="run directory of the flight")
    p.add_argument(flag("out"), type=Path, required=True, help="folder of the hand-out to write")
    p.add_argument(
        flag("imu"),
        metavar="NAME",
        help="hand out imu-NAME.txt (a log with sensor errors) as imu.txt (default: imu.txt)",
    )
    from ins_sim.cli.options import add_force

    add_force(p, "the hand-out's files")


def run(args):
    from ins_sim.app import handout

    return handout.run(args.run_dir, out=args.out, imu=args.imu, force=args.force)
