"""Replaying a recorded run to FlightGear: its truth (truth.csv) or, with ``nav``, one of its
navigation results (nav.csv, nav-NAME.csv), so that a student watches the inertial solution
drift away from where the aircraft flew.

The table's rows are the log's samples (100 Hz); every ``pacing.samples_per_packet`` of them
goes out as an FGNetFDM packet (packets.fdm_values) when its time is due at ``speed`` times
real time, the last row always. A navigation table has no airspeed, no height above the
ground and no weight on wheels: the packet carries the speed over the ground (the flights
fly in still air), lets FlightGear find the height above its own ground, and no wheel down.
"""

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ins_sim.exceptions import InputError, named
from ins_sim.files import runs, tables
from ins_sim.flight.aircraft import load_aircraft
from ins_sim.flight.scenario import Start
from ins_sim.live import link, native, pacing, packets

DEFAULT_AIRCRAFT = "ufo"
"""What FlightGear shows when run.json names no aircraft ins_sim knows."""


@dataclass(frozen=True)
class Replayed:
    """A replay: the table streamed, the packets sent, the simulated span of the table and
    the wall time the replay took (s)."""

    path: Path
    packets: int
    sim_s: float
    wall_s: float


def flightgear_aircraft(settings):
    """FlightGear's aircraft for a run (its run.json ``settings``): the packaged aircraft's
    ``flightgear_aircraft``, else DEFAULT_AIRCRAFT."""
    name = (settings.get("aircraft") or {}).get("name") if isinstance(settings, dict) else None
    if not isinstance(name, str):
        return DEFAULT_AIRCRAFT
    try:
        return load_aircraft(name).flightgear_aircraft
    except InputError:
        return DEFAULT_AIRCRAFT


def _table_path(run_dir, nav):
    if nav is None:
        path = Path(run_dir) / runs.TRUTH_NAME
    else:
        path = runs.result_paths(run_dir, nav or None, "nav")["nav"]
    if not path.is_file():
        hint = (
            "" if nav is None else f"; navigate the run first (navigate RUN [{named('name')} NAME])"
        )
        raise InputError(path, f"no such file{hint}")
    return path


def replay(run_dir, fgfs, *, speed=1.0, nav=None, say=print):
    """Stream a run's truth, or a navigation result of it, to FlightGear in real time.

    Parameters
    ----------
    run_dir : str or Path
        A run directory (truth.csv, run.json).
    fgfs : str or link.Address
        Where FlightGear listens, ``[HOST:]PORT``.
    speed : float
        Times real time, pacing.MIN_SPEED to pacing.MAX_SPEED.
    nav : str or None
        None: the truth; "": nav.csv; NAME: nav-NAME.csv.
    say : callable
        Prints a line for the person (the fgfs command line).

    Returns
    -------
    Replayed
    """
    speed = pacing.check_speed(speed)
    address = fgfs if isinstance(fgfs, link.Address) else link.parse_address(fgfs)
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise InputError(run_dir, "no such run directory")
    path = _table_path(run_dir, nav)
    table = tables.read_csv(path)
    settings = runs.read_settings(run_dir)
    rate_hz = runs.rate_hz_of(settings, run_dir / runs.SETTINGS_NAME)
    t = table["t_s"].to_numpy()
    lat = np.radians(table["lat_deg"].to_numpy())
    lon = np.radians(table["lon_deg"].to_numpy())
    alt = table["alt_m"].to_numpy()
    v = table[["v_east_mps", "v_north_mps", "v_up_mps"]].to_numpy()
    angles = np.radians(table[["psi_deg", "theta_deg", "gamma_deg"]].to_numpy())
    rates = (
        np.gradient(np.unwrap(angles, axis=0), t, axis=0) if len(t) > 1 else np.zeros_like(angles)
    )
    vc = table["vc_mps"].to_numpy() if "vc_mps" in table else None
    agl = table["h_agl_m"].to_numpy() if "h_agl_m" in table else None
    wow = table["wow"].to_numpy() if "wow" in table else None
    first = table.iloc[0]
    start = Start(
        float(first["lat_deg"]),
        float(first["lon_deg"]),
        float(first["alt_m"]),
        float(np.mod(-first["psi_deg"], 360.0)),
    )
    command = link.fgfs_command(flightgear_aircraft(settings), address, start)
    say(f"replaying {path} to FlightGear at {address}, {speed:g} times real time; start it with:")
    say(f"  {link.shown_command(command)}")
    say(link.NO_GPU_HINT)
    every = pacing.samples_per_packet(rate_hz, speed)
    rows = list(range(0, len(t), every))
    if rows[-1] != len(t) - 1:
        rows.append(len(t) - 1)
    sender = link.FdmSender(address)
    pacer = pacing.Pacer(speed)
    wall0 = time.perf_counter()
    try:
        for k in rows:
            values = packets.fdm_values(
                lat[k],
                lon[k],
                alt[k],
                angles[k],
                v[k],
                rates_radps=rates[k],
                vc_mps=None if vc is None else vc[k],
                agl_m=native.NO_AGL_M if agl is None else agl[k],
                wow=0.0 if wow is None else wow[k],
            )
            pacer.wait(t[k])
            sender.send(native.fdm_packet(values))
    finally:
        sender.close()
    return Replayed(
        path=path,
        packets=sender.sent,
        sim_s=float(t[-1] - t[0]),
        wall_s=time.perf_counter() - wall0,
    )
