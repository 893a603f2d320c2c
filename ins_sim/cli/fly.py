"""``ins-sim fly``: fly a scenario (app.fly), scripted or by hand."""

import sys
from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s takeoff                                 # runs/takeoff: imu.txt, truth.csv, run.json
  %(prog)s scenarios/cruise-1h.yaml --duration-s 600 --out runs/short
  %(prog)s bikf-circuit --pilot keyboard           # fly it by hand from a terminal panel
"""


def configure(p):
    from ins_sim.cli.options import add_fgfs_flags, whole_value

    p.add_argument(
        "scenario",
        nargs="?",
        help="a packaged scenario's name (e.g. takeoff; see --list) or a scenario "
        "file (YAML), e.g. scenarios/takeoff.yaml",
    )
    p.add_argument(
        flag("list"),
        action="store_true",
        help="list the packaged scenarios, one line each, and exit",
    )
    p.add_argument(flag("out"), type=Path, help="run directory to write (default runs/NAME)")
    p.add_argument(
        flag("duration_s"),
        type=float,
        help="stop this many seconds of flight after the alignment, s",
    )
    p.add_argument(flag("seed"), type=whole_value, help="random seed, over the scenario's")
    p.add_argument(
        flag("force"),
        action="store_true",
        help="replace a run directory that holds results made from another flight",
    )
    p.add_argument(flag("quiet"), action="store_true", help="no progress bar")
    add_fgfs_flags(p, "stream the flight to FlightGear listening on [HOST:]PORT (UDP)")
    p.add_argument(
        flag("pilot"),
        choices=("scripted", "fgfs", "keyboard"),
        default="scripted",
        help="who flies after the alignment: the scenario's phases (default), a person in "
        "FlightGear's cockpit (with --fgfs), or a person at the keyboard panel",
    )


def run(args):
    from ins_sim.app import fly

    if args.list:
        return fly.scenario_lines()
    progress_of = None
    if not args.quiet and sys.stderr.isatty():
        from ins_sim.cli.progress import flight_bar

        def progress_of(scenario, duration_s):
            return flight_bar(sys.stderr, scenario, duration_s)

    return fly.run(
        args.scenario,
        out=args.out,
        seed=args.seed,
        duration_s=args.duration_s,
        force=args.force,
        pilot=args.pilot,
        fgfs=args.fgfs,
        speed=args.speed,
        progress_of=progress_of,
        say=lambda line: print(line, flush=True),
    )
