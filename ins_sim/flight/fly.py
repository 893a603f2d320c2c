"""Flying a scenario: the JSBSim loop, the truth and the ideal IMU log, and its run directory.

Time line (simulation seconds): the aircraft settles on the ground for ``settle_s``, then the
log starts with the alignment interval of ``align_s`` (brakes on, engines idle), then the
pilot flies the phases. The truth's position and velocity are the IMU's (the CG moved by the
lever arm), the point the log describes and the navigator rebuilds. JSBSim steps at
JSBSIM_RATE_HZ; the state is read at every IMU sample
t_k = settle_s + k / rate_hz (counted in frames, not from JSBSim's accumulated time), and
the log (imu_synth) and the truth (truth) are made from those states at the end, vectorised.

A live session (ins_sim.live) may join the loop: it sees every state (to stream it to
FlightGear, pace the loop to real time, draw a panel), may end the flight, and may give the
pilot that flies after the alignment (a person's controls, flight.hand). It never touches
the flight model during the alignment, so a flight's files are the same with or without it.
"""

import math
import time
from array import array
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ins_sim.constants import JSBSIM_RATE_HZ
from ins_sim.files import imu_log, runs, tables
from ins_sim.flight import imu_synth, jsbsim_fdm, truth
from ins_sim.flight.gnss import DECIMALS, named_fixes
from ins_sim.flight.jsbsim_fdm import FIELD, FIELDS, Fdm
from ins_sim.flight.pilot import FlightError, Pilot
from ins_sim.flight.scenario import Scenario
from ins_sim.sensors.corrupt import named_logs

PROGRESS_EVERY_S = 5.0
"""Simulated seconds between calls of the progress callback."""


@dataclass(frozen=True)
class Flight:
    """A flown scenario.

    states: (n+1, len(FIELDS)) the flight model's state at each sample time (SI, FIELDS order);
    truth: DataFrame of n rows (tables.NAV_COLUMNS and extras); log: the ideal ImuLog of n
    samples; phase_starts: (name, t_s) of each phase begun; wall_s: wall-clock time of the
    flight, writing excluded; jsbsim_version: the flight model's version, for run.json.
    """

    scenario: Scenario
    states: np.ndarray
    truth: pd.DataFrame
    log: imu_log.ImuLog
    phase_starts: tuple
    liftoff_s: float | None
    liftoff_speed_mps: float | None
    duration_s: float | None
    wall_s: float
    jsbsim_version: str
    pilot: str = "scripted"
    end: dict | None = None
    """How a hand-flown run ended: {"reason": "quit" | "duration" | "crash", "t_s", "problem"}
    (None for a scripted flight, which either completes or raises FlightError)."""


def fly(scenario, duration_s=None, progress=None, live=None):
    """Fly a scenario in JSBSim and make its truth and ideal IMU log.

    Parameters
    ----------
    scenario : flight.scenario.Scenario
        The parsed scenario.
    duration_s : float or None
        Stop this many seconds after the alignment; None flies every phase.
    progress : callable or None
        progress(t_s, phase_name, phase_number, n_phases), called every PROGRESS_EVERY_S
        simulated seconds.
    live : object or None
        A live session: ``live.begin(fdm, dt_s)`` after the settling returns the pilot that
        flies after the alignment (None: the scripted Pilot of the scenario's phases);
        ``live.sample(state, t_s)`` at every sample returns why a hand-flown flight ends
        there (a non-empty string), else None. A pilot with ``keeps_crash``
        (flight.hand.HandPilot) ends the flight at a FlightError after the alignment instead
        of raising it, and the Flight's ``end`` says how it ended.

    Returns
    -------
    Flight

    Raises
    ------
    FlightError
        A crash, the envelope left, or a phase whose target is not reached in its time.
    """
    if duration_s is not None and not duration_s > 0.0:
        raise ValueError(f"duration_s must be positive, not {duration_s}")
    wall0 = time.perf_counter()
    ac = scenario.aircraft
    rate_hz = scenario.imu.rate_hz
    steps = int(round(JSBSIM_RATE_HZ / rate_hz))
    dt_s = 1.0 / rate_hz
    fdm = Fdm(ac.model)
    st = scenario.start
    fdm.start(
        st.lat_deg, st.lon_deg, st.elevation_m, st.heading_deg, ac.cg_height_m, ac.settled_pitch_deg
    )
    if not fdm.run(int(round(scenario.settle_s * JSBSIM_RATE_HZ))):
        raise FlightError("settling", scenario.settle_s, "JSBSim stopped")
    pilot = live.begin(fdm, dt_s) if live is not None else None
    if pilot is None:
        pilot = Pilot(ac, scenario.phases, fdm, dt_s)
    sample = live.sample if live is not None else None
    n_align = int(round(scenario.align_s * rate_hz))
    last = None if duration_s is None else n_align + int(round(duration_s * rate_hz))
    every = int(round(PROGRESS_EVERY_S * rate_hz))
    buffer = array("d")
    phase_of = array("h")
    read, extend, run, step = fdm.read, buffer.extend, fdm.run, pilot.step
    alt = FIELD["alt_m"]
    k = 0
    end = None
    try:
        while True:
            t_s = scenario.settle_s + k * dt_s
            state = read()
            extend(state)
            stop = sample(state, t_s) if sample is not None else None
            finished = bool(stop) or (k >= n_align and step(state, t_s))
            phase_of.append(pilot.index)
            if finished or k == last:
                end = (
                    _end("quit", t_s, stop)
                    if stop
                    else _end("duration" if k == last else "done", t_s)
                )
                break
            if k == n_align - 1 and state[alt] != state[alt]:
                raise FlightError("alignment", t_s, "the flight model's state is NaN")
            if not run(steps):
                raise FlightError(pilot.phase_name, t_s, "JSBSim stopped")
            k += 1
            if progress is not None and k % every == 0:
                progress(t_s, pilot.phase_name, pilot.index + 1, len(pilot.phase_names))
    except FlightError as exc:
        if not pilot.keeps_crash or k < n_align:
            raise
        end = _end("crash", exc.t_s, exc.problem)
    states = np.frombuffer(buffer, dtype=np.float64).reshape(-1, len(FIELDS))
    if end is not None and end["reason"] == "crash" and np.isnan(states[-1]).any():
        states = states[:-1]  # the flight model's last state is NaN: the run ends before it
    if len(states) < 2:
        raise FlightError(pilot.phase_name, t_s, "the flight ended before its first sample")
    t = scenario.settle_s + np.arange(len(states)) * dt_s
    log = _ideal_log(states, t, dt_s, scenario.imu.lever_arm_m)
    names = np.asarray(["alignment", *pilot.phase_names], dtype=object)
    phases = np.asarray(phase_of[: len(states) - 1], dtype=np.int64)
    frame = truth.truth_frame(states[:-1], t[:-1], names[phases + 1], scenario.imu.lever_arm_m)
    return Flight(
        scenario=scenario,
        states=states,
        truth=frame,
        log=log,
        phase_starts=tuple(pilot.phase_starts),
        liftoff_s=pilot.liftoff_s,
        liftoff_speed_mps=pilot.liftoff_speed_mps,
        duration_s=duration_s,
        wall_s=time.perf_counter() - wall0,
        jsbsim_version=jsbsim_fdm.version(),
        pilot=pilot.name,
        end=end if pilot.keeps_crash else None,
    )


def _end(reason, t_s, problem=""):
    return {"reason": reason, "t_s": round(t_s, 4), "problem": problem}


def flight_settings(flight):
    """The run.json of a flown scenario (a Flight; docs/formats.md); a hand-flown one adds
    ``pilot`` and ``end``."""
    sc = flight.scenario
    first = flight.truth.iloc[0]
    settings = {
        "scenario": sc.name,
        "scenario_file": str(sc.path),
        "aircraft": {"name": sc.aircraft.name, "jsbsim_model": sc.aircraft.model},
        "start": {
            "lat_deg": float(first["lat_deg"]),
            "lon_deg": float(first["lon_deg"]),
            "alt_m": float(first["alt_m"]),
        },
        "align_s": sc.align_s,
        "settle_s": sc.settle_s,
        "duration_s": flight.duration_s,
        "imu": {
            "rate_hz": sc.imu.rate_hz,
            "lever_arm_m": list(sc.imu.lever_arm_m),
            "increments": "exact",
        },
        "seed": sc.seed,
        "sensor_errors": None,
        "phases": phase_entries(flight),
        "liftoff": None
        if flight.liftoff_s is None
        else {"t_s": round(flight.liftoff_s, 4), "vc_mps": round(flight.liftoff_speed_mps, 3)},
        "versions": runs.versions(jsbsim=flight.jsbsim_version),
    }
    if flight.end is not None:
        settings.update(pilot=flight.pilot, end=flight.end)
    return settings


def write_flight(flight, out_dir, force=False):
    """Write a flight's run directory whole (files.runs.write_run): imu.txt, truth.csv,
    run.json, an imu-NAME.txt for each of the scenario's sensor_errors (drawn with the
    scenario's seed on imu.txt as written, so that ``corrupt`` on the run gives the same
    bytes) and a gnss-NAME.csv for each of its gnss settings (drawn with that seed on the truth
    and log as written, so that ``gnss`` on the run gives the same bytes). A folder holding
    this very run is kept with its results (returns False); one holding results of another is
    replaced only with ``force``; a folder that is not a run, never (write_run checks it)."""
    settings = flight_settings(flight)
    named = flight.scenario.sensor_errors
    corrupted = (
        named_logs(imu_log.as_written(flight.log), named, flight.scenario.seed) if named else []
    )
    if corrupted:
        settings["sensor_errors"] = {name: entry for name, _, entry in corrupted}
    extra = [(runs.corrupted_name(name), log) for name, log, _ in corrupted]
    fixes = {}
    if flight.scenario.gnss:
        truth = tables.as_written(flight.truth, runs.TRUTH_DECIMALS)
        made = named_fixes(
            truth, imu_log.as_written(flight.log), flight.scenario.gnss, flight.scenario.seed
        )
        settings["gnss"] = {name: entry for name, _, entry in made}
        fixes = {entry["file"]: tables.format_csv(frame, DECIMALS) for _, frame, entry in made}
    return runs.write_run(
        out_dir, flight.log, flight.truth, settings, extra, force=force, extra_files=fixes
    )


def phase_entries(flight):
    """run.json's ``phases``: each phase begun, in order, with its start time (s), its kind and
    its targets (the scenario's keys of that kind that are set, docs/formats.md). A hand-flown
    flight has one phase, of kind "hand" and no targets: the scenario's phases were not flown."""
    if flight.pilot != "scripted":
        return [
            {"name": name, "start_s": round(t_s, 4), "kind": "hand", "targets": {}}
            for name, t_s in flight.phase_starts
        ]
    entries = []
    for (name, t_s), phase in zip(flight.phase_starts, flight.scenario.phases):
        entries.append(
            {"name": name, "start_s": round(t_s, 4), "kind": phase.kind, "targets": phase.targets()}
        )
    return entries


def _ideal_log(states, t, dt_s, lever_arm_m):
    columns = jsbsim_fdm.columns
    C = imu_synth.instrument_to_eci(
        *columns(states, "lat_rad", "lon_rad", "psi_rad", "theta_rad", "gamma_rad", "epa_rad").T
    )
    omega_radps, f_mps2 = imu_synth.ideal_imu(
        C,
        columns(states, "r_eci_x_m", "r_eci_y_m", "r_eci_z_m"),
        columns(states, "v_eci_x_mps", "v_eci_y_mps", "v_eci_z_mps"),
        columns(states, "omega_z1_radps", "omega_z2_radps", "omega_z3_radps"),
        dt_s,
        lever_arm_m,
    )
    return imu_log.ImuLog(t_s=t[:-1], omega_dps=np.degrees(omega_radps), f_mps2=f_mps2)


def summary_lines(flight, wall_s):
    """What ``fly`` prints: phases, lift-off, extremes of pitch and bank, final position, speed."""
    truth = flight.truth
    flown = truth["t_s"] >= truth["t_s"].iloc[0] + flight.scenario.align_s
    sim_s = float(truth["t_s"].iloc[-1] - truth["t_s"].iloc[0])
    last = truth.iloc[-1]
    lines = [
        f"flew {flight.scenario.name} ({flight.scenario.aircraft.name}): "
        f"{sim_s:.1f} s of log after {flight.scenario.settle_s:g} s of settling"
    ]
    lines += [f"  {t_s:9.2f} s  {name}" for name, t_s in flight.phase_starts]
    if flight.liftoff_s is not None:
        lines.append(
            f"lift-off at t = {flight.liftoff_s:.2f} s, {flight.liftoff_speed_mps:.1f} m/s "
            "calibrated airspeed"
        )
    else:
        lines.append("no lift-off")
    if flown.any():
        lines.append(
            f"max pitch {truth['theta_deg'][flown].max():.2f} deg, "
            f"max bank {truth['gamma_deg'][flown].abs().max():.2f} deg"
        )
    lines.append(
        f"final position: lat {last['lat_deg']:.6f} deg, lon {last['lon_deg']:.6f} deg, "
        f"alt {last['alt_m']:.1f} m, heading {last['heading_deg']:.1f} deg, {last['vc_mps']:.1f} "
        "m/s"
    )
    if flight.end is not None:
        end = flight.end
        why = {"quit": "the pilot ended it", "duration": "its duration", "crash": "a crash"}
        lines.append(
            f"flown by hand ({flight.pilot}); ended at t = {end['t_s']:.2f} s by "
            f"{why.get(end['reason'], end['reason'])}"
            + (f": {end['problem']}" if end["problem"] else "")
        )
    ratio = sim_s / wall_s if wall_s > 0 else math.inf
    lines.append(f"wall time {wall_s:.2f} s, {ratio:.0f} times real time")
    return lines
