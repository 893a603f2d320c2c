"""The flags several commands share, each defined once: the run argument, the navigator's
choices, the altimeter, the sensor errors, FlightGear's address and pace. Each flag's name is
parameters.flag of the parameter it gives, so that an error naming the parameter names the
flag."""

import argparse
import re
from pathlib import Path

from ins_sim.parameters import flag

SEED_TEXT = re.compile(r"[+-]?[0-9]+\Z")


def whole_value(text):
    """A whole-number flag's value (--seed, --runs, --workers, ...): the int of a whole number,
    else the text itself; the command's check (files.checks.check_seed, which bounds the
    digits, or its range check) refuses what is none in one line naming the flag, where
    argparse's refusal would print its usage and the whole text, 5 000 digits included."""
    if not SEED_TEXT.match(text):
        return text
    try:
        return int(text)
    except ValueError:  # beyond Python's 4300 digits
        return text.lstrip("+")


def add_run(p, what="run directory (default: the newest run under runs/)", name="path"):
    """The optional positional RUN."""
    p.add_argument(name, nargs="?", type=Path, metavar="RUN", help=what)


def add_choice(p, parameter, choice, help_text):
    """A flag choosing a member of the nav.config.Choice ``choice`` by its label (default: its
    first member)."""
    default = choice.labels()[0]
    p.add_argument(
        flag(parameter),
        dest=parameter,
        choices=choice.labels(),
        default=default,
        help=f"{help_text} (default {default})",
    )


def add_altimeter_flags(p, seed):
    """The altimeter's flags of the baro modes (navigate with its noise seed; montecarlo draws
    the noise per run)."""
    from ins_sim.constants import BARO_LOOP_TIME_S

    p.add_argument(
        flag("altimeter.bias_m"),
        dest="baro_bias_m",
        type=float,
        default=0.0,
        help="altimeter bias, m (default 0)",
    )
    p.add_argument(
        flag("altimeter.noise_m"),
        dest="baro_noise_m",
        type=float,
        default=0.0,
        help="altimeter white noise, sigma per sample, m"
        + (" (default 0)" if seed else ", drawn per run (default 0)"),
    )
    if seed:
        p.add_argument(
            flag("altimeter.seed"),
            dest="baro_seed",
            type=whole_value,
            default=0,
            help="seed of the altimeter noise (default 0)",
        )
    p.add_argument(
        flag("altimeter.time_s"),
        dest="baro_time_s",
        type=float,
        default=BARO_LOOP_TIME_S,
        help=f"time constant of the loops' repeated root, s (default {BARO_LOOP_TIME_S:g})",
    )


def altimeter_of(args):
    """The sensors.altimeter.Altimeter of the flags of add_altimeter_flags (it checks them)."""
    from ins_sim.sensors.altimeter import Altimeter

    return Altimeter(
        bias_m=args.baro_bias_m,
        noise_m=args.baro_noise_m,
        seed=getattr(args, "baro_seed", 0),
        time_s=args.baro_time_s,
    )


def add_error_flags(p):
    """--preset and one flag per sensor-error setting (error_model.DESCRIPTIONS)."""
    from ins_sim.sensors.error_model import DESCRIPTIONS, MATRICES
    from ins_sim.sensors.presets import PRESETS

    p.add_argument(
        flag("preset"),
        help=f"base settings, overridden by the flags below: {', '.join(PRESETS)}",
    )
    for key, text in DESCRIPTIONS.items():
        p.add_argument(
            flag(key), dest=key, metavar="A,B,...,I" if key in MATRICES else "X,Y,Z", help=text
        )


def errors_of(args, command):
    """SensorErrors of the --preset and error flags of ``command`` (error_model's checks)."""
    from ins_sim.exceptions import Parameter
    from ins_sim.files import checks
    from ins_sim.sensors.error_model import DESCRIPTIONS, errors_from_mapping

    mapping = {} if args.preset is None else {"preset": args.preset}
    for key in DESCRIPTIONS:
        value = getattr(args, key)
        if value is not None:
            mapping[key] = checks.numbers_from_text(value, Parameter(key))
    return errors_from_mapping(mapping, command, label=flag)


def add_fgfs_flags(p, fgfs_help):
    """FlightGear's address and the pace of a flight shown or flown."""
    p.add_argument(flag("fgfs"), metavar="[HOST:]PORT", help=fgfs_help)
    p.add_argument(
        flag("speed"),
        type=float,
        help="times real time (default 1; 0.3 to 1000): the pace of the flight shown or flown",
    )


def add_log_scale(p):
    """compare's --log / --no-log."""
    p.add_argument(
        flag("log"),
        action=argparse.BooleanOptionalAction,
        default=None,
        help=f"error axes on a log scale ({flag('no_log')}: linear; default: log where the "
        "results' largest errors differ by more than 100 times)",
    )


def add_force(p, what):
    """--force: replace files the command did not write where its own go (files.outputs)."""
    p.add_argument(
        flag("force"),
        action="store_true",
        help=f"replace files of someone else's in the folder where {what} go (without it the "
        "command refuses and names them; other files are always kept)",
    )
