"""``ins-sim class``: a class of variants (app.classroom)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s takeoff --students 3 --seed 1 --out class       # a scenario, flown
  %(prog)s runs/takeoff --roster names.txt --out class     # one name a line, any language
"""


def configure(p):
    from ins_sim.cli.options import whole_value
    from ins_sim.practicum.classroom import DEFAULT_PRESET
    from ins_sim.sensors.presets import PRESETS

    p.add_argument(
        "source",
        metavar="RUN_OR_SCENARIO",
        help="run directory, or a scenario (packaged name or YAML file) to fly",
    )
    p.add_argument(
        flag("students"), type=whole_value, help="number of students (default: the roster's)"
    )
    p.add_argument(flag("roster"), type=Path, help="file of the students' names, one a line")
    p.add_argument(
        flag("preset"),
        default=DEFAULT_PRESET,
        choices=tuple(PRESETS),
        help=f"sensor errors each variant draws (default {DEFAULT_PRESET})",
    )
    p.add_argument(
        flag("seed"), type=whole_value, default=0, help="the class's random seed (default 0)"
    )
    p.add_argument(
        flag("heading_step_deg"),
        type=float,
        default=0.0,
        help="for a scenario: turn each next variant's start heading by this much, deg "
        "(default 0: one flight)",
    )
    p.add_argument(
        flag("duration_s"),
        type=float,
        help="for a scenario: stop this many seconds of flight after the alignment, s",
    )
    p.add_argument(flag("out"), type=Path, required=True, help="class folder to write")
    from ins_sim.cli.options import add_force

    add_force(p, "the class's files")


def run(args):
    from ins_sim.app import classroom

    return classroom.run(
        args.source,
        out=args.out,
        students=args.students,
        roster=args.roster,
        preset=args.preset,
        seed=args.seed,
        heading_step_deg=args.heading_step_deg,
        duration_s=args.duration_s,
        force=args.force,
    )
