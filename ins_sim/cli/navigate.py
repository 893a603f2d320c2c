"""``ins-sim navigate``: rebuild the trajectory from an IMU log (app.navigate)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/takeoff --gravity jsbsim
  %(prog)s runs/turns --method precise --init truth --name floor
  %(prog)s my_log.txt --lat-deg 55.7 --lon-deg 37.6 --alt-m 150 --align-s 180
"""


def configure(p):
    from ins_sim.cli.options import add_altimeter_flags, add_choice
    from ins_sim.nav.config import Gravity, Init, Method, Vertical

    p.add_argument(
        "path",
        nargs="?",
        type=Path,
        help="run directory (imu.txt, run.json, truth.csv) or IMU log file; "
        "default: the newest run under runs/",
    )
    p.add_argument(flag("imu"), help="name of the log inside the run directory (default imu.txt)")
    p.add_argument(
        flag("lat_deg"), type=float, help="start latitude, geodetic, deg (default from run.json)"
    )
    p.add_argument(flag("lon_deg"), type=float, help="start longitude, deg (default from run.json)")
    p.add_argument(
        flag("alt_m"),
        type=float,
        help="start height above the ellipsoid, m (default from run.json)",
    )
    p.add_argument(
        flag("align_s"),
        type=float,
        help="alignment interval at the start of the log, s (default from run.json, else 180)",
    )
    add_choice(
        p,
        "method",
        Method,
        "navigation algorithm: manual (the manual's Euler step) or precise (coning, sculling, "
        "trapezoid)",
    )
    add_choice(
        p,
        "init",
        Init,
        "start: align (the manual's alignment) or truth (the truth.csv state at the end of the "
        "alignment interval)",
    )
    add_choice(p, "gravity", Gravity, "gravity model; manual is eq. 2.1")
    add_choice(
        p,
        "vertical",
        Vertical,
        "vertical channel: free (the manual's), baro2 or baro3 (loops fed by an altimeter made "
        "from truth.csv)",
    )
    add_altimeter_flags(p, seed=True)
    p.add_argument(
        flag("out"),
        type=Path,
        help="folder for nav.csv and the scoring files (default: the run directory)",
    )
    p.add_argument(
        flag("name"),
        help="name of this result: writes nav-NAME.csv, errors-NAME.csv, summary-NAME.json, "
        "report-NAME.html/png beside other results of the run",
    )
    p.add_argument(
        flag("no_report"),
        action="store_true",
        help="with truth, skip report.html and report.png",
    )


def config_of(args):
    """The nav.config.NavigatorConfig of the navigator's flags (it checks them)."""
    from ins_sim.cli.options import altimeter_of
    from ins_sim.nav.config import NavigatorConfig

    return NavigatorConfig(
        method=args.method,
        gravity=args.gravity,
        vertical=args.vertical,
        altimeter=altimeter_of(args),
        init=args.init,
        align_s=args.align_s,
    )


def run(args):
    from ins_sim.app import navigate

    return navigate.run(
        args.path,
        imu=args.imu,
        lat_deg=args.lat_deg,
        lon_deg=args.lon_deg,
        alt_m=args.alt_m,
        config=config_of(args),
        out=args.out,
        name=args.name,
        report=not args.no_report,
    )
