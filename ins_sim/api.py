"""The front door: the only import a notebook or a script needs. Fly a scenario, navigate a
run, score any trajectory, run a Monte Carlo, in the calls that the command line's commands
wrap (ins_sim.app), with the navigator's settings as one NavigatorConfig. ``import ins_sim``
gives fly, navigate and score as ``ins_sim.fly``, ``ins_sim.navigate`` and ``ins_sim.score``.

    run = ins_sim.fly("takeoff", out="runs/takeoff")
    result = ins_sim.navigate("runs/takeoff", gravity="jsbsim")
    result.frame            # the trajectory, indexed by time t_s
    result.scored.summary   # errors against truth.csv
    aided = ins_sim.navigate("runs/takeoff", imu="imu-tactical.txt", gnss="gnss", smooth=True)
    aided.aided.shares      # share of time each error lies inside the filter's 3 sigma
"""

from ins_sim.app.fly import FlownRun, fly
from ins_sim.app.montecarlo import MonteCarloResult, monte_carlo
from ins_sim.app.navigate import NavigationResult, navigate
from ins_sim.app.score import score
from ins_sim.nav.config import Gravity, Init, Method, NavigatorConfig, Vertical
from ins_sim.nav.start import StartPoint
from ins_sim.sensors.altimeter import Altimeter

__all__ = [
    "Altimeter",
    "FlownRun",
    "Gravity",
    "Init",
    "Method",
    "MonteCarloResult",
    "NavigationResult",
    "NavigatorConfig",
    "StartPoint",
    "Vertical",
    "fly",
    "monte_carlo",
    "navigate",
    "score",
]
