"""``ins-sim export``: a run's tracks as KML or GPX (app.export)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/takeoff --kml takeoff.kml                 # open in Google Earth
  %(prog)s runs/takeoff --nav tactical --gpx takeoff.gpx
"""


def configure(p):
    from ins_sim.cli.options import add_run

    add_run(p, name="run_dir")
    p.add_argument(
        flag("nav_name"),
        dest="nav_name",
        metavar="NAME",
        help="the result nav-NAME.csv (default nav.csv, where there is one)",
    )
    p.add_argument(flag("kml"), type=Path, metavar="FILE", help="KML file to write")
    p.add_argument(flag("gpx"), type=Path, metavar="FILE", help="GPX file to write")


def run(args):
    from ins_sim.app import export

    return export.run(args.run_dir, nav_name=args.nav_name, kml=args.kml, gpx=args.gpx)
