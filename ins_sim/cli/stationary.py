"""``ins-sim stationary``: the ideal log of an aircraft at rest (app.stationary)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s --out runs/stationary --lat-deg 55.7 --duration-s 600
  %(prog)s --out runs/equator --lat-deg 0 --psi-deg 90
"""


def configure(p):
    p.add_argument(
        flag("out"),
        type=Path,
        default=Path("runs/stationary"),
        help="run directory to write (default runs/stationary)",
    )
    p.add_argument(flag("lat_deg"), type=float, default=55.7, help="latitude, deg (default 55.7)")
    p.add_argument(flag("lon_deg"), type=float, default=37.6, help="longitude, deg (default 37.6)")
    p.add_argument(
        flag("alt_m"),
        type=float,
        default=150.0,
        help="height above the ellipsoid, m (default 150)",
    )
    p.add_argument(
        flag("psi_deg"),
        type=float,
        default=-30.0,
        help="true heading, counted toward West, deg (default -30)",
    )
    p.add_argument(flag("theta_deg"), type=float, default=0.45, help="pitch, deg (default 0.45)")
    p.add_argument(flag("gamma_deg"), type=float, default=0.0, help="roll, deg (default 0)")
    p.add_argument(
        flag("duration_s"), type=float, default=600.0, help="length of the log, s (default 600)"
    )
    p.add_argument(
        flag("align_s"),
        type=float,
        default=180.0,
        help="alignment interval recorded in run.json, s (default 180)",
    )


def run(args):
    from ins_sim.app import stationary

    return stationary.run(
        args.out,
        lat_deg=args.lat_deg,
        lon_deg=args.lon_deg,
        alt_m=args.alt_m,
        psi_deg=args.psi_deg,
        theta_deg=args.theta_deg,
        gamma_deg=args.gamma_deg,
        duration_s=args.duration_s,
        align_s=args.align_s,
    )
