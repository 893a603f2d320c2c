"""``ins-sim gnss``: GNSS fixes made from a run's flight (app.gnss)."""

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/turns                                    # gnss.csv: 1 Hz, the default receiver
  %(prog)s runs/turns --name outages --outage 300:60 --outage 480:60 --lever-arm-m 0,2,1.5
  %(prog)s runs/turns --name slow --markov-sigma-m 1,2 --markov-tau-s 300 --outlier-rate 0.01 \\
      --outlier-m 50
"""
OUTAGE = "START_S:DURATION_S"


def configure(p):
    from ins_sim.cli.options import add_force, add_run, whole_value
    from ins_sim.sensors.gnss import GnssSettings

    d = GnssSettings()
    add_run(p)
    p.add_argument(
        flag("name"), default="gnss", help="NAME of gnss-NAME.csv (default gnss: gnss.csv)"
    )
    p.add_argument(flag("seed"), type=whole_value, default=0, help="seed of the errors (default 0)")
    p.add_argument(
        flag("rate_hz"),
        type=float,
        default=d.rate_hz,
        help=f"fixes per second, Hz (default {d.rate_hz:g})",
    )
    p.add_argument(
        flag("latency_s"),
        type=float,
        default=d.latency_s,
        help="a fix time-tagged t describes the antenna at t - latency, s (default 0)",
    )
    p.add_argument(
        flag("sigma_m"),
        metavar="H,V",
        help=f"white position error, horizontal per axis and vertical, m (default "
        f"{d.sigma_m[0]:g},{d.sigma_m[1]:g})",
    )
    p.add_argument(
        flag("vel_sigma_mps"),
        type=float,
        default=d.vel_sigma_mps,
        help=f"white velocity error per axis, m/s (default {d.vel_sigma_mps:g})",
    )
    p.add_argument(
        flag("markov_sigma_m"),
        metavar="H,V",
        help="first-order Gauss-Markov position error per axis, steady sigma, m (default 0,0)",
    )
    p.add_argument(flag("markov_tau_s"), type=float, default=0.0, help="its correlation time, s")
    p.add_argument(
        flag("outages"),
        dest="outages",
        action="append",
        metavar=OUTAGE,
        help="no fixes for DURATION_S from START_S after the log's first sample, s (repeatable)",
    )
    p.add_argument(
        flag("outlier_rate"), type=float, default=0.0, help="chance that a fix is an outlier"
    )
    p.add_argument(flag("outlier_m"), type=float, default=0.0, help="an outlier's displacement, m")
    p.add_argument(
        flag("lever_arm_m"),
        metavar="X,Y,Z",
        help="the antenna from the IMU in instrument axes (right wing, nose, up), m (default 0)",
    )
    add_force(p, "the GNSS fixes (gnss-NAME.csv)")


def settings_of(args):
    """The sensors.gnss.GnssSettings of the flags (it checks them)."""
    from ins_sim.exceptions import InputError, Parameter
    from ins_sim.files import checks
    from ins_sim.sensors.gnss import GnssSettings

    values = {
        "rate_hz": args.rate_hz,
        "latency_s": args.latency_s,
        "vel_sigma_mps": args.vel_sigma_mps,
        "markov_tau_s": args.markov_tau_s,
        "outlier_rate": args.outlier_rate,
        "outlier_m": args.outlier_m,
    }
    for key in ("sigma_m", "markov_sigma_m", "lever_arm_m"):
        text = getattr(args, key)
        if text is not None:
            values[key] = tuple(checks.numbers_from_text(text, Parameter(key)))
    outages = []
    for text in args.outages or ():
        start, colon, duration = text.partition(":")
        if not colon:
            raise InputError(Parameter("outages"), f"expected {OUTAGE}, found {checks.shown(text)}")
        outages.append(tuple(checks.numbers_from_text(f"{start},{duration}", Parameter("outages"))))
    values["outages"] = tuple(outages)
    return GnssSettings(**values)


def run(args):
    from ins_sim.app import gnss

    return gnss.run(
        args.path, name=args.name, settings=settings_of(args), seed=args.seed, force=args.force
    )
