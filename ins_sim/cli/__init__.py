"""The command line: ``ins-sim COMMAND`` (or ``python -m ins_sim COMMAND``).

A registry of command modules, in the way pip's ``commands/`` is built: COMMANDS names each
command's module and summary; a module has ``EXAMPLES``, ``configure(parser)`` and
``run(args) -> app.outcome.Outcome`` and is imported only when its command runs, so that
``--help`` and ``--version`` load none of numba, pandas, matplotlib, jsbsim or dask. The
commands only parse and call ins_sim.app; while one runs, messages name parameters by their
flags (exceptions.naming_parameters with parameters.flag). A flag's value may be negative
("--gyro-bias-dph -1,0,2"). Bad input prints one line ``ins_sim: FILE[:LINE]: problem`` on
stderr and exits with app.outcome.Status.BAD_INPUT.
"""

import argparse
import importlib
import os
import re
import signal
import sys
import threading
import warnings
from pathlib import Path

from ins_sim.app.outcome import Status
from ins_sim.exceptions import InputError, naming_parameters, printable
from ins_sim.parameters import flag
from ins_sim.version import __version__

COMMANDS = {
    "fly": ("fly", "fly a scenario in JSBSim and write its truth and ideal IMU log"),
    "replay": (
        "replay",
        "show a recorded run in FlightGear: its truth, or its navigation with --nav",
    ),
    "navigate": ("navigate", "rebuild the trajectory from an IMU log"),
    "score": ("score", "score any trajectory file against a run's truth"),
    "stationary": (
        "stationary",
        "write the ideal log of an aircraft at rest, from the formulas",
    ),
    "corrupt": ("corrupt", "write imu-NAME.txt: the run's log with sensor errors put in"),
    "gnss": ("gnss", "write gnss-NAME.csv: GNSS fixes made from the run's flight"),
    "compare": ("compare", "put several navigation results of one flight side by side"),
    "study": (
        "study",
        "one of the manual's study tasks (section 4.3): simulation against theory",
    ),
    "export": (
        "export",
        "write a run's truth and navigated tracks as KML (Google Earth) or GPX",
    ),
    "handout": ("handout", "what a student receives: the log, the start point, the task"),
    "check": (
        "check",
        "check a trajectory against its hand-out before handing it in (no truth needed)",
    ),
    "grade": (
        "grade",
        "grade a student's trajectory against the flight (RUN TRAJECTORY), or a class's "
        "submissions (CLASS_DIR SUBMISSIONS_DIR)",
    ),
    "class": ("classroom", "a class of variants: a hand-out per student and the teacher's key"),
    "montecarlo": (
        "montecarlo",
        "N realizations of the sensor errors on a run, on Dask, beside the covariance model",
    ),
    "allan": (
        "allan",
        "Allan deviation of a corrupted log's six channels against its sensor-error model",
    ),
    "warmup": (
        "warmup",
        "compile every numerical kernel into numba's cache now, so that no later run compiles",
    ),
}
"""Command name: (module of ins_sim.cli, summary)."""
INSTALLED_NAME = "ins-sim"
"""The program's name when installed (pyproject.toml's console script)."""
NEGATIVE_VALUE = re.compile(r"-[0-9.]")


def program_name(argv0=None):
    """How the program calls itself: ``ins-sim`` when run as the installed command, else
    ``python -m ins_sim``."""
    name = Path(sys.argv[0] if argv0 is None else argv0).name
    return INSTALLED_NAME if name == INSTALLED_NAME else "python -m ins_sim"


def command_module(name):
    """The module of command ``name`` (imported now)."""
    return importlib.import_module(f"ins_sim.cli.{COMMANDS[name][0]}")


def build_parser(prog, chosen=None):
    """The parser of every command; only the command ``chosen`` (None: none) is configured,
    its module imported, so that the others' imports are not paid for."""
    parser = argparse.ArgumentParser(
        prog=prog, description="Inertial navigation practicum: fly, log, navigate, score."
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (_, summary) in COMMANDS.items():
        p = sub.add_parser(
            name,
            help=summary,
            description=summary,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        if name == chosen:
            module = command_module(name)
            p.epilog = module.EXAMPLES
            module.configure(p)
            p.set_defaults(run=module.run)
    return parser


def _join_negative_values(argv):
    """``--flag -1,2,3`` as ``--flag=-1,2,3``: argparse takes "-1,2,3" for an option otherwise."""
    out = []
    for token in argv:
        if out and out[-1].startswith("--") and "=" not in out[-1] and NEGATIVE_VALUE.match(token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


def _chosen(argv):
    """The command named in ``argv`` (its first word that is not an option), or None."""
    first = next((token for token in argv if not token.startswith("-")), None)
    return first if first in COMMANDS else None


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _stdout_closed():
    """The reader of stdout has gone (``| head``): what is left to print goes nowhere, the
    command's work and exit status stand, and Python's flush at exit finds nothing to say."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


FIRST_RUN_NOTE = (
    "this first run compiles the numerical kernels (numba) into its cache, once; later runs "
    "load them and start at once (the warmup command compiles them all ahead of time)"
)


def _say_first_run_compiles(said):
    """Print FIRST_RUN_NOTE on stderr when it is a terminal, the command loaded numba and
    numba's cache is empty (a script or a test reading stderr sees nothing of it)."""
    if "numba" not in sys.modules or not sys.stderr.isatty():
        return
    from ins_sim.files.fixed_point import cache_filled

    if not cache_filled():
        print(f"{said}: {FIRST_RUN_NOTE}", file=sys.stderr, flush=True)


def main(argv=None):
    """Run one command; the exit status is an app.outcome.Status: OK, FLIGHT_FAILED (a flight
    that failed), BAD_INPUT (bad input or a file that cannot be written, one line naming it)
    or INTERRUPTED. Library warnings are not shown: every result is checked for finite
    numbers instead."""
    argv = _join_negative_values(sys.argv[1:] if argv is None else list(argv))
    prog = program_name()
    said = prog.split()[-1]
    args = build_parser(prog, _chosen(argv)).parse_args(argv)
    from ins_sim.files import atomic

    _say_first_run_compiles(said)

    already = len(atomic.committed)
    previous = signal.getsignal(signal.SIGTERM)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _interrupt)
    try:
        with warnings.catch_warnings(), naming_parameters(flag):
            warnings.simplefilter("ignore")
            try:
                outcome = args.run(args)
            except InputError as exc:
                print(f"{said}: {exc}", file=sys.stderr)
                return Status.BAD_INPUT
        try:
            for line in outcome.lines:
                print(printable(line))
            sys.stdout.flush()
        except BrokenPipeError:
            _stdout_closed()
        if outcome.problem is not None:
            print(f"{said}: {printable(outcome.problem)}", file=sys.stderr)
        return outcome.status
    except OSError as exc:
        where = printable(exc.filename or "")
        print(f"{said}: {where}: {printable(exc.strerror or exc)}", file=sys.stderr)
        return Status.BAD_INPUT
    except KeyboardInterrupt:
        done = atomic.committed[already:]
        told = "nothing written" if not done else f"complete before it: {', '.join(map(str, done))}"
        print(f"{said}: interrupted; {told}", file=sys.stderr)
        return Status.INTERRUPTED
    finally:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, previous)
