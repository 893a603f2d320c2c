"""``ins-sim allan``: the Allan deviation of a corrupted log (app.allan)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/stationary --imu tactical     # after: corrupt runs/stationary --preset tactical
  %(prog)s runs/stationary --imu vbias --out /tmp/allan
"""


def configure(p):
    from ins_sim.cli.options import add_force, add_run

    add_run(p)
    p.add_argument(
        flag("imu"), required=True, help="NAME of imu-NAME.txt in the run (written by corrupt)"
    )
    p.add_argument(flag("out"), type=Path, help="folder to write instead of RUN/allan-NAME")
    add_force(p, "the Allan deviation's files")


def run(args):
    from ins_sim.app import allan

    return allan.run(args.path, imu=args.imu, out=args.out, force=args.force)
