"""The command line: ``python -m ins_sim COMMAND`` (or ``ins-sim COMMAND``).

A thin layer: every command parses its flags and calls the Python API. A flag's value may be
negative ("--gyro-bias-dph -1,0,2"). Bad input prints one line ``ins_sim: FILE[:LINE]: problem``
on stderr and exits with status 2.
"""

import argparse
import os
import re
import signal
import sys
import threading
import time
import warnings
from pathlib import Path

from ins_sim.exceptions import InputError


def _add_altimeter_flags(p, seed):
    """The altimeter's flags of the baro modes (navigate with its noise seed; montecarlo draws
    the noise per run)."""
    from ins_sim.constants import BARO_LOOP_TIME_S

    p.add_argument("--baro-bias-m", type=float, default=0.0, help="altimeter bias, m (default 0)")
    p.add_argument(
        "--baro-noise-m",
        type=float,
        default=0.0,
        help="altimeter white noise, sigma per sample, m"
        + (" (default 0)" if seed else ", drawn per run (default 0)"),
    )
    if seed:
        p.add_argument(
            "--baro-seed", type=int, default=0, help="seed of the altimeter noise (default 0)"
        )
    p.add_argument(
        "--baro-time-s",
        type=float,
        default=BARO_LOOP_TIME_S,
        help=f"time constant of the loops' repeated root, s (default {BARO_LOOP_TIME_S:g})",
    )


def _altimeter(args):
    """The sensors.altimeter.Altimeter of the flags of _add_altimeter_flags, each checked."""
    from ins_sim.files import checks
    from ins_sim.nav.vertical import BARO_TIME_LIMITS_S
    from ins_sim.sensors.altimeter import Altimeter

    return Altimeter(
        bias_m=checks.flag(args.baro_bias_m, "--baro-bias-m", "m", -BARO_MAX_M, BARO_MAX_M),
        noise_m=checks.flag(args.baro_noise_m, "--baro-noise-m", "m", 0.0, BARO_MAX_M),
        seed=checks.check_seed(getattr(args, "baro_seed", 0), "--baro-seed"),
        time_s=checks.flag(args.baro_time_s, "--baro-time-s", "s", *BARO_TIME_LIMITS_S),
    )


def _navigate(args):
    from ins_sim import api

    altimeter = _altimeter(args)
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
        init=args.init,
        altimeter=altimeter,
        out=args.out,
        name=args.name,
        write=True,
        report=not args.no_report,
    )
    for line in result.lines:
        print(line)
    print(f"wrote {', '.join(str(p) for p in result.written)}")
    for path in result.written:
        if Path(path).suffix == ".html":
            print(f"open {path}")
    return 0


def _flag(key):
    return "--" + key.replace("_", "-")


def _errors_of(args, command):
    """SensorErrors of the --preset and error flags of ``command``."""
    from ins_sim.files import checks
    from ins_sim.sensors.error_model import DESCRIPTIONS, errors_from_mapping

    mapping = {} if args.preset is None else {"preset": args.preset}
    for key in DESCRIPTIONS:
        value = getattr(args, key)
        if value is not None:
            mapping[key] = checks.numbers_from_text(value, _flag(key))
    return errors_from_mapping(mapping, command, label=_flag)


def _corrupt(args):
    from ins_sim.files import checks, runs
    from ins_sim.sensors.corrupt import corrupt_run

    errors = _errors_of(args, "corrupt")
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


BARO_MAX_M = 1e4
"""Largest altimeter bias or noise a flag may give, m."""
MAX_FLIGHT_S = 1e6
"""Longest flight or stationary log a flag may ask for, s (11.6 days)."""
ANGLE_LIMITS_DEG = {
    "psi_deg": (-180.0, 180.0),
    "theta_deg": (-90.0, 90.0),
    "gamma_deg": (-180.0, 180.0),
}


def _stationary(args):
    from ins_sim.files import checks, runs
    from ins_sim.flight import stationary

    for key, (unit, low, high, why) in runs.START_LIMITS.items():
        checks.flag(getattr(args, key), _flag(key), unit, low, high, why)
    for key, (low, high) in ANGLE_LIMITS_DEG.items():
        checks.flag(getattr(args, key), _flag(key), "deg", low, high)
    align_s = checks.flag(args.align_s, "--align-s", "s", *runs.ALIGN_LIMITS_S)
    duration_s = checks.flag(args.duration_s, "--duration-s", "s", 1.0, MAX_FLIGHT_S)
    if duration_s <= align_s:
        raise InputError(
            "--duration-s", f"{duration_s:g} s is not longer than the alignment of {align_s:g} s"
        )
    log, written = stationary.write_stationary_run(
        args.out,
        args.lat_deg,
        args.lon_deg,
        args.alt_m,
        args.psi_deg,
        args.theta_deg,
        args.gamma_deg,
        duration_s,
        align_s,
    )
    what = "wrote" if written else "kept (it already holds this very run)"
    print(
        f"{what} {args.out}: {len(log)} samples of a stationary aircraft at lat {args.lat_deg} deg"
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
    if args.preset is not None and args.name != "budget":
        raise InputError("--preset", f"study {args.name} takes no sensor preset; study budget does")
    module = importlib.import_module(f"ins_sim.studies.{args.name}")
    result = module.run(args.run_dir, **({} if args.preset is None else {"preset": args.preset}))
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
        "--preset",
        help="study budget: the sensor preset of its last line (default tactical)",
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

    lines, written = compare_page.compare(
        args.results, labels=args.labels, out=args.out, log=args.log
    )
    for line in lines:
        print(line)
    print(f"wrote {', '.join(str(p) for p in written)}")
    return 0


PROGRESS_AFTER_S = 2.0
"""A progress bar appears only for runs that have already taken this much wall time."""
BAR_FORMAT = (
    "{desc:<22} {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f} s flown [{elapsed}<{remaining}]"
)
"""The bar: phase, share of the expected log, simulated seconds, wall time spent and left."""


def _progress_bar(stream, scenario, duration_s=None, delay_s=PROGRESS_AFTER_S):
    """(show, close) for flight.fly's progress callback: a tqdm bar on ``stream``, shown once
    ``delay_s`` of wall time have passed, of the simulated time against the scenario's
    expected length (flight.timeline.Timeline), with tqdm's estimate of the wall time left;
    close(end_s) fills it to the log's length."""
    from tqdm import tqdm

    from ins_sim.flight.timeline import Timeline

    timeline = Timeline(scenario, duration_s)
    bar = tqdm(
        total=timeline.expected_s(scenario.settle_s, 0),
        file=stream,
        delay=delay_s,
        bar_format=BAR_FORMAT,
        dynamic_ncols=True,
    )

    def show(t_s, phase, number, total):
        bar.total = timeline.expected_s(t_s, number)
        bar.set_description_str(phase[:22], refresh=False)
        bar.update(t_s - scenario.settle_s - bar.n)

    def close(end_s=None):
        if end_s is not None:
            bar.total = end_s
            bar.set_description_str("flown", refresh=False)
            bar.update(end_s - bar.n)
        bar.close()

    return show, close


def _fly(args):
    from ins_sim import api
    from ins_sim.files import checks, packaged, runs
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
    checks.flag(args.duration_s, "--duration-s", "s", 0.01, MAX_FLIGHT_S)
    live = args.fgfs is not None or args.pilot != "scripted" or args.speed is not None
    if live:
        from ins_sim.live import session

        session.check_live(args.pilot, args.fgfs, 1.0 if args.speed is None else args.speed)
    scenario = load_scenario(args.scenario, seed=args.seed)
    out = args.out if args.out is not None else runs.RUNS_DIR / scenario.name
    runs.check_run_target(out)
    show, close = (
        _progress_bar(sys.stderr, scenario, args.duration_s)
        if not args.quiet and sys.stderr.isatty() and not live
        else (None, lambda end_s=None: None)
    )
    wall0 = time.perf_counter()
    try:
        if live:
            flown = session.fly_live(
                scenario,
                out,
                fgfs=args.fgfs,
                speed=1.0 if args.speed is None else args.speed,
                pilot=args.pilot,
                duration_s=args.duration_s,
                say=lambda line: print(line, flush=True),
                force=args.force,
            )
        else:
            flown = api.fly(
                scenario, out, duration_s=args.duration_s, progress=show, force=args.force
            )
    except (FlightError, FlightModelError) as exc:
        close()
        print(f"ins_sim: {args.scenario}: {exc}", file=sys.stderr)
        return 1
    close(len(flown.flight.log.t_s) / scenario.imu.rate_hz)
    for line in flying.summary_lines(flown.flight, time.perf_counter() - wall0):
        print(line)
    if flown.written:
        print(f"wrote {out}")
    else:
        print(f"{out} already holds this very flight (the same bytes): kept it and its results")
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
    p.add_argument(
        "--force",
        action="store_true",
        help="replace a run directory that holds results made from another flight",
    )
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
    from ins_sim.nav.earth import GRAVITY_MODELS
    from ins_sim.nav.navigator import METHODS
    from ins_sim.nav.start import INITS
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
        "--method",
        choices=METHODS,
        default="manual",
        help="navigation algorithm: manual (the manual's Euler step, default) or precise "
        "(coning, sculling, trapezoid)",
    )
    p.add_argument(
        "--init",
        choices=INITS,
        default="align",
        help="start: align (the manual's alignment, default) or truth (the truth.csv state at "
        "the end of the alignment interval)",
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
    _add_altimeter_flags(p, seed=True)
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


def _add_error_flags(p):
    """--preset and one flag per sensor-error setting (error_model.DESCRIPTIONS)."""
    from ins_sim.sensors.error_model import DESCRIPTIONS, MATRICES
    from ins_sim.sensors.presets import PRESETS

    p.add_argument(
        "--preset", help=f"base settings, overridden by the flags below: {', '.join(PRESETS)}"
    )
    for key, text in DESCRIPTIONS.items():
        p.add_argument(
            _flag(key), dest=key, metavar="A,B,...,I" if key in MATRICES else "X,Y,Z", help=text
        )


def _add_corrupt(sub):
    p = sub.add_parser(
        "corrupt", help="write imu-NAME.txt: the run's log with sensor errors put in"
    )
    p.add_argument(
        "path", nargs="?", type=Path, help="run directory (default: the newest run under runs/)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the random terms (default 0)")
    p.add_argument(
        "--name",
        help="NAME of imu-NAME.txt and of the settings in run.json "
        "(default: the preset, else custom)",
    )
    _add_error_flags(p)
    p.set_defaults(run=_corrupt)


def _count_bar(stream):
    """A progress callback (done, total) drawing a tqdm bar of runs on ``stream``, and its
    close."""
    from tqdm import tqdm

    bar = []

    def show(done, total):
        if not bar:
            bar.append(tqdm(total=total, unit="run", file=stream, leave=False, dynamic_ncols=True))
        bar[0].update(done - bar[0].n)

    def close():
        if bar:
            bar[0].close()

    return show, close


def _montecarlo(args):
    from ins_sim.files import runs
    from ins_sim.montecarlo import runner

    errors = _errors_of(args, "montecarlo")
    run_dir = runs.latest_run() if args.path is None else args.path
    show, close = (
        _count_bar(sys.stderr) if not args.quiet and sys.stderr.isatty() else (None, lambda: None)
    )
    done = [0]

    def progress(number, total):
        done[0] = number
        if show is not None:
            show(number, total)

    wall0 = time.perf_counter()
    try:
        result = runner.monte_carlo(
            run_dir,
            args.runs,
            errors,
            seed=args.seed,
            preset=args.preset,
            name=args.name,
            out=args.out,
            gravity=args.gravity,
            vertical=args.vertical,
            altimeter=_altimeter(args),
            step_s=args.step_s,
            workers=args.workers,
            scheduler=args.scheduler,
            dashboard_port=args.dashboard_port,
            resume=args.resume,
            report=not args.no_report,
            progress=progress,
        )
    except KeyboardInterrupt:
        close()
        print(
            f"ins_sim: interrupted after {done[0]} of {args.runs} runs; the completed batches "
            "are kept: run the same command with --resume to go on",
            file=sys.stderr,
        )
        return 130
    close()
    wall_s = time.perf_counter() - wall0
    computed = args.runs - result.resumed_runs
    print(
        f"{args.runs} runs ({result.resumed_runs} from earlier batches) in {wall_s:.1f} s: "
        f"{computed / wall_s:.2f} runs/s"
    )
    for line in runner.end_lines(result.summary):
        print(line)
    print(f"wrote {', '.join(str(p) for p in result.written)}")
    return 0


def _allan(args):
    from ins_sim.files import runs
    from ins_sim.montecarlo.allan_page import allan

    run_dir = runs.latest_run() if args.path is None else args.path
    table, written = allan(run_dir, args.imu, out=args.out)
    print(table.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    print(f"wrote {', '.join(str(p) for p in written)}")
    return 0


def _add_allan(sub):
    p = sub.add_parser(
        "allan",
        help="Allan deviation of a corrupted log's six channels against its sensor-error model",
    )
    p.add_argument(
        "path", nargs="?", type=Path, help="run directory (default: the newest run under runs/)"
    )
    p.add_argument(
        "--imu", required=True, help="NAME of imu-NAME.txt in the run (written by corrupt)"
    )
    p.add_argument("--out", type=Path, help="folder to write instead of RUN/allan-NAME")
    p.set_defaults(run=_allan)


def _add_montecarlo(sub):
    from ins_sim.nav.earth import GRAVITY_MODELS
    from ins_sim.nav.vertical import VERTICAL_MODES

    p = sub.add_parser(
        "montecarlo",
        help="N realizations of the sensor errors on a run, on Dask, beside the covariance model",
    )
    p.add_argument(
        "path", nargs="?", type=Path, help="run directory (default: the newest run under runs/)"
    )
    p.add_argument("--runs", type=int, required=True, help="number of realizations N (>= 2)")
    p.add_argument(
        "--seed", type=int, default=0, help="seed S; realization k draws from (S, k) (default 0)"
    )
    _add_error_flags(p)
    p.add_argument(
        "--gravity", choices=GRAVITY_MODELS, default="manual", help="gravity model (default manual)"
    )
    p.add_argument(
        "--vertical",
        choices=VERTICAL_MODES,
        default="free",
        help="vertical channel: free, baro2 or baro3 (altimeter from truth.csv)",
    )
    _add_altimeter_flags(p, seed=False)
    p.add_argument(
        "--step-s",
        type=float,
        help="time step of the statistics, s (default 1, or 10 for flights over an hour)",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        type=int,
        default=os.cpu_count() or 1,
        help="worker processes of the local Dask cluster on 127.0.0.1 (default: the cores)",
    )
    where.add_argument(
        "--scheduler", help="address tcp://HOST:PORT of a running Dask scheduler to use instead"
    )
    p.add_argument(
        "--dashboard-port",
        type=int,
        help="serve the local cluster's Dask dashboard on 127.0.0.1:PORT (needs bokeh; "
        "default: none)",
    )
    p.add_argument(
        "--name", help="NAME of the folder montecarlo-NAME (default: the preset, else custom)"
    )
    p.add_argument("--out", type=Path, help="folder to write instead of RUN/montecarlo-NAME")
    p.add_argument(
        "--resume",
        action="store_true",
        help="take the realizations an interrupted run of the same settings kept",
    )
    p.add_argument(
        "--no-report", action="store_true", help="skip montecarlo.html and montecarlo.png"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=_montecarlo)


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


def _export(args):
    from ins_sim.report.export import export

    run_dir = args.run_dir if args.run_dir is not None else _latest_run()
    lines, written = export(run_dir, nav_name=args.nav, kml=args.kml, gpx=args.gpx)
    for line in lines:
        print(line)
    print(f"wrote {', '.join(str(p) for p in written)}")
    return 0


def _latest_run():
    from ins_sim.files import runs

    return runs.latest_run()


def _add_export(sub):
    p = sub.add_parser(
        "export", help="write a run's truth and navigated tracks as KML (Google Earth) or GPX"
    )
    p.add_argument(
        "run_dir",
        nargs="?",
        type=Path,
        metavar="RUN",
        help="run directory (default: the newest run under runs/)",
    )
    p.add_argument(
        "--nav",
        metavar="NAME",
        help="the result nav-NAME.csv (default nav.csv, where there is one)",
    )
    p.add_argument("--kml", type=Path, metavar="FILE", help="KML file to write")
    p.add_argument("--gpx", type=Path, metavar="FILE", help="GPX file to write")
    p.set_defaults(run=_export)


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
    p.add_argument(
        "--log",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="error axes on a log scale (--no-log: linear; default: log where the results' "
        "largest errors differ by more than 100 times)",
    )
    p.set_defaults(run=_compare)


def _handout(args):
    from ins_sim.practicum.handout import write_handout

    written = write_handout(args.run_dir, args.out, imu=args.imu)
    print(
        f"wrote {args.out}: {', '.join(p.name for p in written)} (the log, the start point and "
        "the task; nothing of the flight itself)"
    )
    return 0


def _add_handout(sub):
    p = sub.add_parser(
        "handout", help="what a student receives: the log, the start point, the task"
    )
    p.add_argument("run_dir", type=Path, metavar="RUN", help="run directory of the flight")
    p.add_argument("--out", type=Path, required=True, help="folder of the hand-out to write")
    p.add_argument(
        "--imu",
        metavar="NAME",
        help="hand out imu-NAME.txt (a log with sensor errors) as imu.txt (default: imu.txt)",
    )
    p.set_defaults(run=_handout)


def _grade(args):
    from ins_sim.practicum import class_grades, classroom, grade

    if (args.first / classroom.KEY_DIR / classroom.ROSTER_NAME).is_file():
        if args.imu is not None:
            raise InputError("--imu", "a class's roster names each student's log")
        lines, written = class_grades.grade_class(
            args.first, args.second, criteria=args.criteria, out=args.out
        )
    else:
        _, lines, written = grade.grade_files(
            args.first, args.second, imu=args.imu, criteria=args.criteria, out=args.out
        )
    for line in lines:
        print(line)
    print(f"wrote {', '.join(str(p) for p in written)}")
    return 0


def _add_grade(sub):
    p = sub.add_parser(
        "grade",
        help="grade a student's trajectory against the flight (RUN TRAJECTORY), or a class's "
        "submissions (CLASS_DIR SUBMISSIONS_DIR)",
    )
    p.add_argument(
        "first", type=Path, metavar="RUN_OR_CLASS", help="run directory, or a class folder"
    )
    p.add_argument(
        "second",
        type=Path,
        metavar="TRAJECTORY_OR_SUBMISSIONS",
        help="the student's trajectory file, or the folder of a class's submissions",
    )
    p.add_argument(
        "--imu",
        metavar="NAME",
        help="the log the student was given: imu-NAME.txt (default imu.txt)",
    )
    p.add_argument(
        "--criteria", type=Path, help="grading criteria, YAML (default: the packaged criteria.yaml)"
    )
    p.add_argument(
        "--out",
        type=Path,
        help="folder to write (default: STEM-grade beside the trajectory; grades/ in the class "
        "folder)",
    )
    p.set_defaults(run=_grade)


def _class(args):
    from ins_sim.flight.jsbsim_fdm import FlightModelError
    from ins_sim.flight.pilot import FlightError
    from ins_sim.practicum.classroom import make_class

    try:
        lines = make_class(
            args.source,
            args.out,
            students=args.students,
            roster=args.roster,
            preset=args.preset,
            seed=args.seed,
            heading_step_deg=args.heading_step_deg,
            duration_s=args.duration_s,
        )
    except (FlightError, FlightModelError) as exc:
        print(f"ins_sim: {args.source}: {exc}", file=sys.stderr)
        return 1
    for line in lines:
        print(line)
    print(
        f"wrote {args.out}: hand-outs in {args.out / 'handouts'}, the teacher's key in "
        f"{args.out / 'key'}"
    )
    return 0


def _add_class(sub):
    from ins_sim.practicum.classroom import DEFAULT_PRESET
    from ins_sim.sensors.presets import PRESETS

    p = sub.add_parser(
        "class", help="a class of variants: a hand-out per student and the teacher's key"
    )
    p.add_argument(
        "source",
        metavar="RUN_OR_SCENARIO",
        help="run directory, or a scenario (packaged name or YAML file) to fly",
    )
    p.add_argument("--students", type=int, help="number of students (default: the roster's)")
    p.add_argument("--roster", type=Path, help="file of the students' names, one a line")
    p.add_argument(
        "--preset",
        default=DEFAULT_PRESET,
        choices=tuple(PRESETS),
        help=f"sensor errors each variant draws (default {DEFAULT_PRESET})",
    )
    p.add_argument("--seed", type=int, default=0, help="the class's random seed (default 0)")
    p.add_argument(
        "--heading-step-deg",
        type=float,
        default=0.0,
        help="for a scenario: turn each next variant's start heading by this much, deg "
        "(default 0: one flight)",
    )
    p.add_argument(
        "--duration-s",
        type=float,
        help="for a scenario: stop this many seconds of flight after the alignment, s",
    )
    p.add_argument("--out", type=Path, required=True, help="class folder to write")
    p.set_defaults(run=_class)


COMMANDS = [
    _add_fly,
    _add_replay,
    _add_navigate,
    _add_stationary,
    _add_corrupt,
    _add_compare,
    _add_study,
    _add_export,
    _add_handout,
    _add_grade,
    _add_class,
    _add_montecarlo,
    _add_allan,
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


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None):
    """Run one command; the exit status is 0, 1 (a flight that failed), 2 (bad input or a file
    that cannot be written, one line naming it) or 130 (interrupted). Library warnings are
    not shown: every result is checked for finite numbers instead."""
    from ins_sim.files import atomic

    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    already = len(atomic.committed)
    previous = signal.getsignal(signal.SIGTERM)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _interrupt)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return args.run(args)
    except InputError as exc:
        print(f"ins_sim: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"ins_sim: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        done = atomic.committed[already:]
        told = "nothing written" if not done else f"complete before it: {', '.join(map(str, done))}"
        print(f"ins_sim: interrupted; {told}", file=sys.stderr)
        return 130
    finally:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, previous)
