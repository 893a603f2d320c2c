"""``ins-sim score``: any trajectory scored against a run's truth (app.score)."""

from pathlib import Path

EXAMPLES = """examples:
  %(prog)s runs/takeoff runs/takeoff/nav.csv
  %(prog)s runs/turns my_navigation.csv
"""


def configure(p):
    p.add_argument("run_dir", type=Path, metavar="RUN", help="run directory with truth.csv")
    p.add_argument(
        "nav_path",
        type=Path,
        metavar="NAV_CSV",
        help="the trajectory: a CSV of navigate's columns (nav.csv's t_s, lat_deg, ...)",
    )


def run(args):
    from ins_sim.app import score

    return score.run(args.run_dir, args.nav_path)
