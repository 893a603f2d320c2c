"""The command line: ``python -m ins_sim COMMAND`` (or ``ins-sim COMMAND``).

A thin layer: every command parses its flags and calls the Python API. A flag's value may be
negative ("--gyro-bias-dph -1,0,2"). Bad input prints one line ``ins_sim: FILE[:LINE]: problem``
on stderr and exits with status 2.
"""

import argparse
import re
import sys
import time
from pathlib import Path

from ins_sim.exceptions import InputError


def _navigate(args):
    from ins_sim import api
    from ins_sim.sensors.altimeter import Altimeter

    altimeter = Altimeter(
        bias_m=args.baro_bias_m,
        noise_m=args.baro_noise_m,
        seed=args.baro_seed,
        time_s=args.baro_time_s,
    )
    result = api.navigate(
        args.path,
        imu=args.imu,
        lat_deg=args.lat_deg,
        lon_deg=args.lon_deg,
        alt_m=args.alt_m,
        align_s=args.align_s,
        method=args.method,
        gravity=args.gravity,
        vertical=args.vertical,
        altimeter=altimeter,
        out=args.out,
        name=args.name,
        write=True,
        report=not args.no_report,
    )
    for line in result.lines:
        print(line)
    print(f"wrote {', '.join(str(p) for p in result.written)}")
    return 0


def _flag(key):
    return "--" + key.replace("_", "-")


def _corrupt(args):
    from ins_sim.files import checks, runs
    from ins_sim.sensors.corrupt import corrupt_run
    from ins_sim.sensors.error_model import DESCRIPTIONS, errors_from_mapping

    mapping = {} if args.preset is None else {"preset": args.preset}
    for key in DESCRIPTIONS:
        value = getattr(args, key)
        if value is not None:
            mapping[key] = checks.numbers_from_text(value, _flag(key))
    errors = errors_from_mapping(mapping, "corrupt", label=_flag)
    seed = checks.check_seed(args.seed, "--seed")
    run_dir = runs.latest_run() if args.path is None else args.path
    name = args.name if args.name is not None else args.preset or "custom"
    out_path = corrupt_run(run_dir, errors, seed, name, preset=args.preset)
    print(
        f"wrote {out_path} (sensor errors {name!r}, seed {seed}); recorded in "
        f"{Path(run_dir) / runs.SETTINGS_NAME}"
    )
    print(f"navigate it with: python -m ins_sim navigate {run_dir} --imu {out_path.name}")
    return 0


def _stationary(args):
    from ins_sim.flight import stationary

    log = stationary.write_stationary_run(
        args.out,
        args.lat_deg,
        args.lon_deg,
        args.alt_m,
        args.psi_deg,
        args.theta_deg,
        args.gamma_deg,
        args.duration_s,
        args.align_s,
    )
    print(
        f"wrote {args.out}: {len(log)} samples of a stationary aircraft at lat {args.lat_deg} deg"
    )
    return 0


def _study(args):
    import importlib

    from ins_sim.studies import USE_A_FLIGHT, common

    if args.run_dir is not None and args.name not in USE_A_FLIGHT:
        raise InputError(
            args.run_dir,
            f"study {args.name} works at rest and takes no run; "
            f"only {', '.join(USE_A_FLIGHT)} study a flight",
        )
    module = importlib.import_module(f"ins_sim.studies.{args.name}")
    result = module.run(args.run_dir)
    print(result.table.to_string(index=False))
    for path in common.write(result, args.out):
        print(f"wrote {path}")
    return 0


def _add_study(sub):
    from ins_sim.studies import STUDIES

    p = sub.add_parser(
        "study", help="one of the manual's study tasks (section 4.3): simulation against theory"
    )
    p.add_argument("name", choices=STUDIES, help="the study")
    p.add_argument(
        "run_dir",
        nargs="?",
        type=Path,
        metavar="RUN",
        help="run directory to study, where the study uses a flight",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("docs/studies"),
        help="folder for NAME.csv, NAME.png, NAME.md (default docs/studies)",
    )
    p.set_defaults(run=_study)


def _compare(args):
    from ins_sim.report import compare_page

    lines, written = compare_page.compare(args.results, labels=args.labels, out=args.out)
    for line in lines:
        print(line)
    print(f"wrote {', '.join(str(p) for p in written)}")
    return 0


PROGRESS_AFTER_S = 2.0
"""A progress bar appears only for runs that have already taken this much wall time."""
BAR_WIDTH = 30


def _progress_bar(stream):
    """A progress callback for flight.fly drawing a one-line bar of the phases on ``stream``."""
    wall0 = time.perf_counter()
    shown = []

    def show(t_s, phase, number, total):
        if time.perf_counter() - wall0 < PROGRESS_AFTER_S:
            return
        filled = int(BAR_WIDTH * max(number - 1, 0) / total)
        stream.write(
            f"\r[{'#' * filled}{'.' * (BAR_WIDTH - filled)}] phase {max(number, 0)}/{total} "
            f"{phase[:24]:<24} t = {t_s:7.1f} s"
        )
        stream.flush()
        shown.append(True)

    def close():
        if shown:
            stream.write("\r" + " " * (BAR_WIDTH + 60) + "\r")
            stream.flush()

    return show, close


def _fly(args):
    from ins_sim import api
    from ins_sim.files import packaged, runs
    from ins_sim.flight import fly as flying
    from ins_sim.flight.jsbsim_fdm import FlightModelError
    from ins_sim.flight.pilot import FlightError
    from ins_sim.flight.scenario import load_scenario

    if args.list:
        for name in packaged.names("scenarios"):
            print(f"{name:<16} {load_scenario(name).description}")
        return 0
    if args.scenario is None:
        raise InputError("fly", "give a scenario: a packaged name (see --list) or a .yaml file")
    if args.duration_s is not None and not 0.0 < args.duration_s < float("inf"):
        raise InputError("--duration-s", f"{args.duration_s:g} s: expected a positive flight time")
    live = args.fgfs is not None or args.pilot != "scripted" or args.speed is not None
    if live:
        from ins_sim.live import session

        session.check_live(args.pilot, args.fgfs, 1.0 if args.speed is None else args.speed)
    scenario = load_scenario(args.scenario, seed=args.seed)
    out = args.out if args.out is not None else runs.RUNS_DIR / scenario.name
    runs.check_run_target(out)
    show, close = (
        _progress_bar(sys.stderr)
        if not args.quiet and sys.stderr.isatty() and not live
        else (None, lambda: None)
    )
    wall0 = time.perf_counter()
    try:
        if live:
            flight = session.fly_live(
                scenario,
                out,
                fgfs=args.fgfs,
                speed=1.0 if args.speed is None else args.speed,
                pilot=args.pilot,
                duration_s=args.duration_s,
                say=lambda line: print(line, flush=True),
            )
        else:
            flight = api.fly(scenario, out, duration_s=args.duration_s, progress=show).flight
    except (FlightError, FlightModelError) as exc:
        close()
        print(f"ins_sim: {args.scenario}: {exc}", file=sys.stderr)
        return 1
    close()
    for line in flying.summary_lines(flight, time.perf_counter() - wall0):
        print(line)
    print(f"wrote {out}")
    return 0


def _add_fly(sub):
    p = sub.add_parser("fly", help="fly a scenario in JSBSim and write its truth and ideal IMU log")
    p.add_argument(
        "scenario",
        nargs="?",
        help="a packaged scenario's name (e.g. takeoff; see --list) or a scenario "
        "file (YAML), e.g. scenarios/takeoff.yaml",
    )
    p.add_argument(
        "--list", action="store_true", help="list the packaged scenarios, one line each, and exit"
    )
    p.add_argument("--out", type=Path, help="run directory to write (default runs/<scenario name>)")
    p.add_argument(
        "--duration-s", type=float, help="stop this many seconds of flight after the alignment, s"
    )
    p.add_argument("--seed", type=int, help="random seed, over the scenario's")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_fgfs_flags(p, "stream the flight to FlightGear listening on [HOST:]PORT (UDP)")
    p.add_argument(
        "--pilot",
        choices=("scripted", "fgfs", "keyboard"),
        default="scripted",
        help="who flies after the alignment: the scenario's phases (default), a person in "
        "FlightGear's cockpit (with --fgfs), or a person at the keyboard panel",
    )
    p.set_defaults(run=_fly)


def _add_fgfs_flags(p, fgfs_help):
    p.add_argument("--fgfs", metavar="[HOST:]PORT", help=fgfs_help)
    p.add_argument(
        "--speed",
        type=float,
        help="times real time (default 1; 0.3 to 1000): the pace of the flight shown or flown",
    )


def _replay(args):
    from ins_sim.files import runs
    from ins_sim.live import replay

    if args.fgfs is None:
        raise InputError("replay", "give --fgfs [HOST:]PORT: where FlightGear listens")
    run_dir = runs.latest_run() if args.run_dir is None else args.run_dir
    done = replay.replay(
        run_dir,
        args.fgfs,
        speed=1.0 if args.speed is None else args.speed,
        nav=args.nav,
        say=lambda line: print(line, flush=True),
    )
    print(
        f"replayed {done.path}: {done.packets} packets over {done.sim_s:.1f} s of flight "
        f"in {done.wall_s:.1f} s"
    )
    return 0


def _add_replay(sub):
    p = sub.add_parser(
        "replay", help="show a recorded run in FlightGear: its truth, or its navigation with --nav"
    )
    p.add_argument(
        "run_dir",
        nargs="?",
        type=Path,
        metavar="RUN",
        help="run directory (default: the newest run under runs/)",
    )
    _add_fgfs_flags(p, "FlightGear listening on [HOST:]PORT (UDP); required")
    p.add_argument(
        "--nav",
        nargs="?",
        const="",
        metavar="NAME",
        help="replay the navigation result nav-NAME.csv (nav.csv without NAME) instead of the "
        "truth: watch the inertial solution drift",
    )
    p.set_defaults(run=_replay)


def _add_navigate(sub):
    from ins_sim.constants import BARO_LOOP_TIME_S
    from ins_sim.nav.earth import GRAVITY_MODELS
    from ins_sim.nav.navigator import METHODS
    from ins_sim.nav.vertical import VERTICAL_MODES

    p = sub.add_parser("navigate", help="rebuild the trajectory from an IMU log")
    p.add_argument(
        "path",
        nargs="?",
        type=Path,
        help="run directory (imu.txt, run.json, truth.csv) or IMU log file; "
        "default: the newest run under runs/",
    )
    p.add_argument("--imu", help="name of the log inside the run directory (default imu.txt)")
    p.add_argument(
        "--lat-deg", type=float, help="start latitude, geodetic, deg (default from run.json)"
    )
    p.add_argument("--lon-deg", type=float, help="start longitude, deg (default from run.json)")
    p.add_argument(
        "--alt-m", type=float, help="start height above the ellipsoid, m (default from run.json)"
    )
    p.add_argument(
        "--align-s",
        type=float,
        help="alignment interval at the start of the log, s (default from run.json, else 180)",
    )
    p.add_argument(
        "--method", choices=METHODS, default="manual", help="navigation algorithm (default manual)"
    )
    p.add_argument(
        "--gravity",
        choices=GRAVITY_MODELS,
        default="manual",
        help="gravity model (default manual, eq. 2.1)",
    )
    p.add_argument(
        "--vertical",
        choices=VERTICAL_MODES,
        default="free",
        help="vertical channel: free (the manual's), baro2 or baro3 "
        "(loops fed by an altimeter made from truth.csv)",
    )
    p.add_argument("--baro-bias-m", type=float, default=0.0, help="altimeter bias, m (default 0)")
    p.add_argument(
        "--baro-noise-m",
        type=float,
        default=0.0,
        help="altimeter white noise, sigma per sample, m (default 0)",
    )
    p.add_argument(
        "--baro-seed", type=int, default=0, help="seed of the altimeter noise (default 0)"
    )
    p.add_argument(
        "--baro-time-s",
        type=float,
        default=BARO_LOOP_TIME_S,
        help=f"time constant of the loops' repeated root, s (default {BARO_LOOP_TIME_S:g})",
    )
    p.add_argument(
        "--out",
        type=Path,
        help="folder for nav.csv and the scoring files (default: the run directory)",
    )
    p.add_argument(
        "--name",
        help="name of this result: writes nav-NAME.csv, errors-NAME.csv, summary-NAME.json, "
        "report-NAME.html/png beside other results of the run",
    )
    p.add_argument(
        "--no-report", action="store_true", help="with truth, skip report.html and report.png"
    )
    p.set_defaults(run=_navigate)


def _add_corrupt(sub):
    from ins_sim.sensors.error_model import DESCRIPTIONS, MATRICES
    from ins_sim.sensors.presets import PRESETS

    p = sub.add_parser(
        "corrupt", help="write imu-NAME.txt: the run's log with sensor errors put in"
    )
    p.add_argument(
        "path", nargs="?", type=Path, help="run directory (default: the newest run under runs/)"
    )
    p.add_argument(
        "--preset", help=f"base settings, overridden by the flags below: {', '.join(PRESETS)}"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the random terms (default 0)")
    p.add_argument(
        "--name",
        help="NAME of imu-NAME.txt and of the settings in run.json "
        "(default: the preset, else custom)",
    )
    for key, text in DESCRIPTIONS.items():
        p.add_argument(
            _flag(key), dest=key, metavar="A,B,...,I" if key in MATRICES else "X,Y,Z", help=text
        )
    p.set_defaults(run=_corrupt)


def _add_stationary(sub):
    p = sub.add_parser(
        "stationary", help="write the ideal log of an aircraft at rest, from the formulas"
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("runs/stationary"),
        help="run directory to write (default runs/stationary)",
    )
    p.add_argument("--lat-deg", type=float, default=55.7, help="latitude, deg (default 55.7)")
    p.add_argument("--lon-deg", type=float, default=37.6, help="longitude, deg (default 37.6)")
    p.add_argument(
        "--alt-m", type=float, default=150.0, help="height above the ellipsoid, m (default 150)"
    )
    p.add_argument(
        "--psi-deg",
        type=float,
        default=-30.0,
        help="true heading, counted toward West, deg (default -30)",
    )
    p.add_argument("--theta-deg", type=float, default=0.45, help="pitch, deg (default 0.45)")
    p.add_argument("--gamma-deg", type=float, default=0.0, help="roll, deg (default 0)")
    p.add_argument(
        "--duration-s", type=float, default=600.0, help="length of the log, s (default 600)"
    )
    p.add_argument(
        "--align-s",
        type=float,
        default=180.0,
        help="alignment interval recorded in run.json, s (default 180)",
    )
    p.set_defaults(run=_stationary)


def _add_compare(sub):
    p = sub.add_parser("compare", help="put several navigation results of one flight side by side")
    p.add_argument(
        "results",
        nargs="+",
        type=Path,
        metavar="RUN_OR_NAV",
        help="run directory (its nav.csv) or navigation CSV (nav.csv, nav-NAME.csv); two or more",
    )
    p.add_argument(
        "--labels",
        nargs="+",
        help="legend label of each result, in order (default: its name, or method and gravity)",
    )
    p.add_argument(
        "--out",
        type=Path,
        help="folder for compare.html, compare.png, compare.json "
        "(default: compare/ in the first result's folder)",
    )
    p.set_defaults(run=_compare)


COMMANDS = [
    _add_fly,
    _add_replay,
    _add_navigate,
    _add_stationary,
    _add_corrupt,
    _add_compare,
    _add_study,
]


def build_parser():
    from ins_sim import __version__

    parser = argparse.ArgumentParser(
        prog="ins_sim", description="Inertial navigation practicum: fly, log, navigate, score."
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in COMMANDS:
        add(sub)
    return parser


NEGATIVE_VALUE = re.compile(r"-[0-9.]")


def _join_negative_values(argv):
    """``--flag -1,2,3`` as ``--flag=-1,2,3``: argparse takes "-1,2,3" for an option otherwise."""
    out = []
    for token in argv:
        if out and out[-1].startswith("--") and "=" not in out[-1] and NEGATIVE_VALUE.match(token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    try:
        return args.run(args)
    except InputError as exc:
        print(f"ins_sim: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"ins_sim: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
