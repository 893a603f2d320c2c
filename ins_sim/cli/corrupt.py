"""``ins-sim corrupt``: a run's log with sensor errors put in (app.corrupt)."""

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/stationary --preset tactical --seed 1        # writes imu-tactical.txt
  %(prog)s runs/stationary --accel-bias-mps2 0,0,0.0098 --name vbias
"""


def configure(p):
    from ins_sim.cli.options import add_error_flags, add_force, add_run, whole_value

    add_run(p)
    p.add_argument(
        flag("seed"), type=whole_value, default=0, help="seed of the random terms (default 0)"
    )
    p.add_argument(
        flag("name"),
        help="NAME of imu-NAME.txt and of the settings in run.json "
        "(default: the preset, else custom)",
    )
    add_error_flags(p)
    add_force(p, "the corrupted logs (imu-NAME.txt)")


def run(args):
    from ins_sim.app import corrupt
    from ins_sim.cli.options import errors_of

    return corrupt.run(
        args.path,
        errors=errors_of(args, "corrupt"),
        seed=args.seed,
        name=args.name,
        preset=args.preset,
        force=args.force,
    )
