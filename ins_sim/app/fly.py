"""``fly``: fly a scenario in JSBSim, scripted or by hand, and write its run directory.

One sequence for every flight: check the request, load the scenario, check the target
folder, fly (flight.fly.fly; with a live session of FlightGear or the keyboard panel,
live.session.fly_live, which supplies the person's pilot and the stream), write the run
(flight.fly.write_flight), say what was flown.
"""

import time
from dataclasses import dataclass
from pathlib import Path

from ins_sim.app.outcome import Outcome, Status
from ins_sim.constants import MAX_FLIGHT_S
from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.files import checks, packaged, runs


@dataclass(frozen=True)
class FlownRun:
    """A flown scenario (flight.fly.Flight) and the run directory it was written to (None
    when it was not written)."""

    flight: "Flight"  # noqa: F821 (flight.fly.Flight, loaded with JSBSim by fly())
    run_dir: Path | None
    written: bool = False
    """False when the run directory already held this very flight and was kept."""

    @property
    def lines(self):
        """What ``fly`` prints of the flight."""
        from ins_sim.flight.fly import summary_lines

        return summary_lines(self.flight, self.flight.wall_s)


def fly(
    scenario,
    out=None,
    *,
    duration_s=None,
    seed=None,
    progress=None,
    force=False,
    pilot="scripted",
    fgfs=None,
    speed=None,
    say=print,
):
    """Fly a scenario in JSBSim and, with ``out``, write its run directory.

    Parameters
    ----------
    scenario : str, Path or flight.scenario.Scenario
        A packaged scenario's name ("takeoff"), a scenario file, or a parsed scenario.
    out : str, Path or None
        Run directory to write (imu.txt, truth.csv, run.json); None writes nothing.
    duration_s : float or None
        Stop this many seconds of flight after the alignment.
    seed : int or None
        Random seed over the scenario's.
    progress : callable or None
        progress(t_s, phase_name, phase_number, n_phases), every few simulated seconds.
    force : bool
        Replace a run directory that holds results of another flight.
    pilot : str
        Who flies after the alignment: "scripted" (the scenario's phases), "fgfs" (a person
        in FlightGear's cockpit, with ``fgfs``) or "keyboard" (a person at the terminal panel).
    fgfs : str or None
        ``[HOST:]PORT`` of a FlightGear to show the flight in (live.session).
    speed : float or None
        Times real time of a live flight (default 1).
    say : callable
        Prints a line for the person of a live flight (the fgfs command line, the countdown).

    Returns
    -------
    FlownRun
        The flight (truth, ideal log, phases, lift-off) and its run directory.
    """
    from ins_sim.flight import fly as flying  # JSBSim loads here, not for a navigator-only user

    scenario, duration_s, speed = _request(scenario, seed, duration_s, pilot, fgfs, speed)
    if out is not None:
        runs.check_run_target(out)
    if speed is not None:
        from ins_sim.live import session

        flight = session.fly_live(
            scenario, duration_s=duration_s, fgfs=fgfs, speed=speed, pilot=pilot, say=say
        )
    else:
        flight = flying.fly(scenario, duration_s=duration_s, progress=progress)
    written = out is not None and flying.write_flight(flight, out, force=force)
    return FlownRun(flight, None if out is None else Path(out), written)


def _request(scenario, seed, duration_s, pilot, fgfs, speed):
    """(Scenario, duration_s, speed) of a flight asked for, each checked: the speed of a live
    flight (with FlightGear or a person; live.session.check_live), None for a plain one."""
    from ins_sim.flight.scenario import Scenario, load_scenario

    if fgfs is not None or pilot != "scripted" or speed is not None:
        from ins_sim.live import session

        speed = session.check_live(pilot, fgfs, 1.0 if speed is None else speed)
    if duration_s is not None:
        duration_s = checks.number(
            duration_s, Parameter("duration_s"), None, "s", 0.01, MAX_FLIGHT_S
        )
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario, seed=seed)
    elif seed is not None:
        raise ValueError("give the seed in the Scenario, or a scenario name or file with seed=")
    return scenario, duration_s, speed


def scenario_lines():
    """``fly --list``: each packaged scenario's name and description, one a line."""
    from ins_sim.flight.scenario import load_scenario

    return Outcome(
        [f"{name:<16} {load_scenario(name).description}" for name in packaged.names("scenarios")]
    )


def run(
    scenario,
    *,
    out=None,
    seed=None,
    duration_s=None,
    force=False,
    pilot="scripted",
    fgfs=None,
    speed=None,
    progress_of=None,
    say=print,
):
    """The ``fly`` command: fly ``scenario`` (the parameters as fly's) into ``out`` (default
    runs/NAME), with the progress callbacks (show, close) that ``progress_of(scenario,
    duration_s)`` gives for a scripted flight (None: no progress shown). A flight that fails
    ends with Status.FLIGHT_FAILED and nothing written."""
    from ins_sim.flight.fly import summary_lines
    from ins_sim.flight.jsbsim_fdm import FlightModelError
    from ins_sim.flight.pilot import FlightError

    if scenario is None:
        raise InputError(
            "fly", f"give a scenario: a packaged name (see {named('list')}) or a .yaml file"
        )
    parsed, duration_s, speed = _request(scenario, seed, duration_s, pilot, fgfs, speed)
    if pilot == "scripted":
        for note in parsed.notes:
            say(note)
    target = Path(out) if out is not None else runs.RUNS_DIR / parsed.name
    runs.check_run_target(target)
    show, close = (None, lambda end_s=None: None)
    if progress_of is not None and speed is None:
        show, close = progress_of(parsed, duration_s)
    wall0 = time.perf_counter()
    try:
        flown = fly(
            parsed,
            target,
            duration_s=duration_s,
            progress=show,
            force=force,
            pilot=pilot,
            fgfs=fgfs,
            speed=speed,
            say=say,
        )
    except (FlightError, FlightModelError) as exc:
        close()
        return Outcome(status=Status.FLIGHT_FAILED, problem=f"{scenario}: {exc}")
    flight = flown.flight
    close(len(flight.log.t_s) / flight.scenario.imu.rate_hz)
    lines = summary_lines(flight, time.perf_counter() - wall0)
    if flown.written:
        lines.append(f"wrote {target}")
    else:
        lines.append(
            f"{target} already holds this very flight (the same bytes): kept it and its results"
        )
    return Outcome(lines, [target] if flown.written else [])
