"""``replay``: a recorded run shown again in FlightGear, its truth or, with ``nav``, one of its
navigation results (live.replay)."""

from ins_sim.app.outcome import Outcome
from ins_sim.exceptions import InputError, named
from ins_sim.files import runs


def run(run_dir=None, *, fgfs, speed=None, nav=None, say=print):
    """Stream the run ``run_dir`` (default: the newest) to the FlightGear at ``fgfs``
    (``[HOST:]PORT``) at ``speed`` times real time (default 1); ``nav`` None for the truth,
    "" for nav.csv, NAME for nav-NAME.csv."""
    from ins_sim.live import replay

    if fgfs is None:
        raise InputError("replay", f"give {named('fgfs')} [HOST:]PORT: where FlightGear listens")
    run_dir = runs.latest_run() if run_dir is None else run_dir
    done = replay.replay(run_dir, fgfs, speed=1.0 if speed is None else speed, nav=nav, say=say)
    return Outcome(
        [
            f"replayed {done.path}: {done.packets} packets over {done.sim_s:.1f} s of flight "
            f"in {done.wall_s:.1f} s"
        ]
    )
