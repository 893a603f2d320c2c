"""``ins-sim replay``: a recorded run shown again in FlightGear (app.replay)."""

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/bikf-circuit --fgfs 5500 --speed 4   # its truth, 4x faster
  %(prog)s runs/bikf-circuit --fgfs 5500 --nav       # its navigation (nav.csv) instead
"""


def configure(p):
    from ins_sim.cli.options import add_fgfs_flags, add_run

    add_run(p, name="run_dir")
    add_fgfs_flags(p, "FlightGear listening on [HOST:]PORT (UDP); required")
    p.add_argument(
        flag("nav"),
        nargs="?",
        const="",
        metavar="NAME",
        help="replay the navigation result nav-NAME.csv (nav.csv without NAME) instead of the "
        "truth: watch the inertial solution drift",
    )


def run(args):
    from ins_sim.app import replay

    return replay.run(
        args.run_dir,
        fgfs=args.fgfs,
        speed=args.speed,
        nav=args.nav,
        say=lambda line: print(line, flush=True),
    )
