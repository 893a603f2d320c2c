"""``ins-sim montecarlo``: N realizations of the sensor errors on a run (app.montecarlo)."""

import os
import sys
from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s runs/cruise-1h --runs 1000 --preset tactical --gravity jsbsim
  %(prog)s runs/cruise-1h --runs 1000 --preset tactical --scheduler tcp://HOST:8786
  %(prog)s runs/cruise-1h --runs 1000 --preset tactical --resume        # after Ctrl-C
  %(prog)s runs/turns --runs 200 --preset tactical --gnss-settings      # the filter, gnss defaults
  %(prog)s runs/turns --runs 200 --preset tactical --gnss-settings gnss # run.json gnss.gnss
"""


def configure(p):
    from ins_sim.cli.options import (
        add_altimeter_flags,
        add_choice,
        add_error_flags,
        add_force,
        add_run,
        whole_value,
    )
    from ins_sim.nav.config import Gravity, Vertical

    add_run(p)
    p.add_argument(
        flag("n_runs"),
        dest="n_runs",
        type=whole_value,
        required=True,
        help="number of realizations N (>= 2)",
    )
    p.add_argument(
        flag("seed"),
        type=whole_value,
        default=0,
        help="seed S; realization k draws from (S, k) (default 0)",
    )
    add_error_flags(p)
    add_choice(p, "gravity", Gravity, "gravity model")
    add_choice(
        p, "vertical", Vertical, "vertical channel: free, baro2 or baro3 (altimeter from truth.csv)"
    )
    add_altimeter_flags(p, seed=False)
    p.add_argument(
        flag("gnss_settings"),
        nargs="?",
        const="",
        metavar="NAME",
        help="run the matched Kalman filter with GNSS fixes drawn per realization: the settings "
        "run.json records under gnss.NAME, or without NAME the gnss command's defaults; writes "
        "consistency.csv (averaged NEES and NIS with their chi^2 95 %% bands)",
    )
    p.add_argument(
        flag("gnss_sigma_m"),
        metavar="H,V",
        help="the filter's white GNSS position sigma, horizontal and vertical, m (default: the "
        "GNSS settings'; another value makes a mismatched filter)",
    )
    p.add_argument(
        flag("gnss_vel_sigma_mps"),
        type=float,
        metavar="S",
        help="the filter's white GNSS velocity sigma, m/s (default: the GNSS settings')",
    )
    p.add_argument(
        flag("step_s"),
        type=float,
        help="time step of the statistics, s (default 1, or 10 for flights over an hour)",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        flag("workers"),
        type=whole_value,
        default=os.cpu_count() or 1,
        help="worker processes of the local Dask cluster on 127.0.0.1 (default: the cores)",
    )
    where.add_argument(
        flag("scheduler"), help="address tcp://HOST:PORT of a running Dask scheduler to use instead"
    )
    p.add_argument(
        flag("dashboard_port"),
        type=whole_value,
        help="serve the local cluster's Dask dashboard on 127.0.0.1:PORT (needs bokeh; "
        "default: none)",
    )
    p.add_argument(
        flag("name"), help="NAME of the folder montecarlo-NAME (default: the preset, else custom)"
    )
    p.add_argument(flag("out"), type=Path, help="folder to write instead of RUN/montecarlo-NAME")
    add_force(p, "the Monte Carlo's files")
    p.add_argument(
        flag("resume"),
        action="store_true",
        help="take the realizations an interrupted run of the same settings kept",
    )
    p.add_argument(
        flag("no_report"), action="store_true", help="skip montecarlo.html and montecarlo.png"
    )
    p.add_argument(flag("quiet"), action="store_true", help="no progress bar")


def run(args):
    from ins_sim.app import montecarlo
    from ins_sim.cli.options import altimeter_of, errors_of
    from ins_sim.exceptions import Parameter
    from ins_sim.files import checks
    from ins_sim.nav.config import NavigatorConfig
    from ins_sim.sensors.gnss import GnssSettings

    errors = errors_of(args, "montecarlo")
    gnss = GnssSettings() if args.gnss_settings == "" else args.gnss_settings
    sigma_m = args.gnss_sigma_m
    if sigma_m is not None:
        sigma_m = tuple(checks.numbers_from_text(sigma_m, Parameter("gnss_sigma_m")))
    config = NavigatorConfig(
        gravity=args.gravity, vertical=args.vertical, altimeter=altimeter_of(args)
    )
    show, close = None, lambda: None
    if not args.quiet and sys.stderr.isatty():
        from ins_sim.cli.progress import count_bar

        show, close = count_bar(sys.stderr)
    try:
        return montecarlo.run(
            args.path,
            n_runs=args.n_runs,
            errors=errors,
            progress=show,
            seed=args.seed,
            preset=args.preset,
            name=args.name,
            out=args.out,
            config=config,
            step_s=args.step_s,
            workers=args.workers,
            scheduler=args.scheduler,
            dashboard_port=args.dashboard_port,
            resume=args.resume,
            report=not args.no_report,
            force=args.force,
            gnss_settings=gnss,
            gnss_sigma_m=sigma_m,
            gnss_vel_sigma_mps=args.gnss_vel_sigma_mps,
        )
    finally:
        close()
