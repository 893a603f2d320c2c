"""``ins-sim study``: one of the manual's study tasks (app.study)."""

from pathlib import Path

from ins_sim.parameters import flag

EXAMPLES = """examples:
  %(prog)s vertical                          # docs/studies/vertical.{csv,png,md}
  %(prog)s budget runs/cruise-1h --preset tactical
  %(prog)s position runs/cruise-1h --out /tmp/studies
  %(prog)s outage runs/cruise-1h --imu imu-tactical.txt
"""


def configure(p):
    from ins_sim.studies import STUDIES

    p.add_argument("name", choices=STUDIES, help="the study")
    p.add_argument(
        "run_dir",
        nargs="?",
        type=Path,
        metavar="RUN",
        help="run directory to study, where the study uses a flight",
    )
    p.add_argument(
        flag("preset"),
        help="study budget: the sensor preset of its last line (default tactical)",
    )
    p.add_argument(
        flag("imu"),
        metavar="FILE",
        help="study outage: the corrupted log of the run (default: its only imu-NAME.txt)",
    )
    p.add_argument(
        flag("gnss"),
        metavar="NAME",
        help="study outage: the receiver of run.json's gnss.NAME (default: the gnss defaults)",
    )
    p.add_argument(
        flag("out"),
        type=Path,
        default=Path("docs/studies"),
        help="folder for NAME.csv, NAME.png, NAME.md (default docs/studies)",
    )


def run(args):
    from ins_sim.app import study

    return study.run(
        args.name, args.run_dir, preset=args.preset, imu=args.imu, gnss=args.gnss, out=args.out
    )
