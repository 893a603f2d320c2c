"""``ins-sim compare``: several navigation results of one flight side by side (app.compare)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/takeoff runs/takeoff/nav-tactical.csv --labels ideal tactical
  %(prog)s runs/stationary runs/stationary/nav-somi.csv --labels "eq. 2.1" WGS-84 --log
"""


def configure(p):
    from ins_sim.cli.options import add_log_scale

    p.add_argument(
        "results",
        nargs="+",
        type=Path,
        metavar="RUN_OR_NAV",
        help="run directory (its nav.csv) or navigation CSV (nav.csv, nav-NAME.csv); two or more",
    )
    p.add_argument(
        flag("labels"),
        nargs="+",
        help="legend label of each result, in order (default: its name, or method and gravity)",
    )
    p.add_argument(
        flag("out"),
        type=Path,
        help="folder for compare.html, compare.png, compare.json "
        "(default: compare/ in the first result's folder)",
    )
    add_log_scale(p)


def run(args):
    from ins_sim.app import compare

    return compare.run(args.results, labels=args.labels, out=args.out, log=args.log)
