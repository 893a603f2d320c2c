"""``ins-sim navigate``: rebuild the trajectory from an IMU log (app.navigate)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/takeoff --gravity jsbsim
  %(prog)s runs/turns --method precise --init truth --name floor
  %(prog)s my_log.txt --lat-deg 55.7 --lon-deg 37.6 --alt-m 150 --align-s 180
  %(prog)s runs/takeoff --imu imu-tactical.txt --gnss gnss --smooth --name aided
  %(prog)s runs/turns --gnss fixes.csv --gnss-sigma-m 2,4 --imu-model tactical
"""


def configure(p):
    from ins_sim.cli.options import add_altimeter_flags, add_choice, add_force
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
        f"trapezoid; the only method {flag('gnss')} runs, and its default there)",
    )
    p.set_defaults(method=None)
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
        flag("gnss"),
        metavar="NAME|FILE",
        help="aid the navigation with GNSS fixes (error-state Kalman filter): NAME of the run's "
        "gnss-NAME.csv (gnss: gnss.csv), whose run.json record gives the filter's lever arm, "
        "latency and sigmas, or any GNSS file; writes filter-NAME.csv and updates-NAME.csv too",
    )
    p.add_argument(
        flag("gnss_sigma_m"),
        metavar="H,V",
        help="the filter's white GNSS position sigma, horizontal per axis and vertical, m "
        "(default: the run.json record of the fixes; per-row sigmas of the file override)",
    )
    p.add_argument(
        flag("gnss_vel_sigma_mps"),
        metavar="S",
        help="the filter's white GNSS velocity sigma per axis, m/s (default as for the position)",
    )
    p.add_argument(
        flag("imu_model"),
        metavar="PRESET|FILE.yaml",
        help="the filter's IMU model: a preset or a YAML file of the keys of corrupt and a "
        "scenario's sensor_errors (default: run.json's sensor_errors record of the log; needed "
        "for the ideal imu.txt)",
    )
    p.add_argument(
        flag("smooth"),
        action="store_true",
        help="also run the RTS smoother: nav-NAME-smoothed.csv and filter-NAME-smoothed.csv",
    )
    p.add_argument(
        flag("no_report"),
        action="store_true",
        help="with truth, skip report.html and report.png",
    )
    add_force(p, "the result's files")


def config_of(args):
    """The nav.config.NavigatorConfig of the navigator's flags (it checks them)."""
    from ins_sim.cli.options import altimeter_of
    from ins_sim.nav.config import Method, NavigatorConfig

    default = Method.PRECISE if args.gnss is not None else Method.MANUAL
    return NavigatorConfig(
        method=args.method or default,
        gravity=args.gravity,
        vertical=args.vertical,
        altimeter=altimeter_of(args),
        init=args.init,
        align_s=args.align_s,
    )


def aiding_of(args):
    """The GNSS parameters of navigate from the flags (the library checks the values)."""
    from ins_sim.exceptions import Parameter
    from ins_sim.files import checks

    def numbers(key):
        text = getattr(args, key)
        return None if text is None else tuple(checks.numbers_from_text(text, Parameter(key)))

    vel = numbers("gnss_vel_sigma_mps")
    return {
        "gnss": args.gnss,
        "gnss_sigma_m": numbers("gnss_sigma_m"),
        "gnss_vel_sigma_mps": vel[0] if vel is not None and len(vel) == 1 else vel,
        "imu_model": args.imu_model,
        "smooth": args.smooth,
    }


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
        force=args.force,
        **aiding_of(args),
    )
