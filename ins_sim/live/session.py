"""A live flight: the project's JSBSim loop (flight.fly) run in real time (times ``speed``),
shown in FlightGear, flown by the scripted pilot or by a person (FlightGear's cockpit or the
keyboard panel), and recorded as every run is.

The session joins ``fly`` through its ``live`` hook (LiveFlight): after the settling it
hands over the person's pilot (flight.hand.HandPilot), then at every sample it waits until
the sample is due (pacing.Pacer), sends every ``samples_per_packet``-th state to FlightGear
(packets.state_packet), lets the person's panel or cockpit read its controls, and tells the
person when the alignment is over. It reads the flight model and never commands it, so a
scripted flight writes the same bytes with or without FlightGear. A hand-flown run ends on
the person's word (``q``, Ctrl-C, SIGTERM), at ``duration_s``, or at a crash (FlightGear falling
silent pauses it, live.cockpit); run.json records ``pilot`` and ``end``.
"""

import signal
import sys

from ins_sim.exceptions import InputError, Parameter, named
from ins_sim.flight import fly as flying
from ins_sim.flight.hand import HandPilot
from ins_sim.live import cockpit, keyboard, link, pacing, packets

PILOTS = ("scripted", "fgfs", "keyboard")
COUNTDOWN_EVERY_S = 30.0
"""Simulated seconds between the alignment's countdown messages."""


class LiveFlight:
    """The ``live`` hook of flight.fly: pacing, packets to FlightGear, the person's controls.

    scenario: the flight; speed: times real time; sender: a link.FdmSender or None; person:
    a cockpit.FlightGearCockpit, a keyboard.KeyboardPanel or None (the scripted pilot);
    say: prints a line for the person.
    """

    def __init__(self, scenario, speed, sender, person, say):
        self.scenario = scenario
        self.sender = sender
        self.person = person
        self.say = getattr(person, "say", None) or say
        self.pacer = pacing.Pacer(speed)
        self.every = pacing.samples_per_packet(scenario.imu.rate_hz, speed)
        self.align_end_s = scenario.settle_s + scenario.align_s
        self.interrupted = None
        self.fdm = None
        self.dt_s = None
        self._k = 0
        self._previous = None
        self._next_countdown_s = scenario.settle_s
        self._aligned = False

    def _send(self, state):
        if self.sender is not None:
            fdm = self.fdm
            self.sender.send(
                packets.state_packet(state, self._previous, self.dt_s, fdm.engines, fdm.cockpit())
            )

    def begin(self, fdm, dt_s):
        """After the settling: the person's pilot (None for the scripted one)."""
        self.fdm, self.dt_s = fdm, dt_s
        if self.person is None:
            return None
        self.person.begin(
            fdm,
            lambda: self._send(fdm.read()),
            lambda: self.interrupted,
            self.say,
            self.pacer.restart,
        )
        return HandPilot(self.scenario.aircraft, fdm, self.person.controls, self.person.name)

    def sample(self, state, t_s):
        """One sample: pace, stream, the person's turn; why the run ends here, or None."""
        self.pacer.wait(t_s)
        if self._k % self.every == 0:
            self._send(state)
        self._k += 1
        self._previous = state
        if self.person is None:
            return None
        self._tell(t_s)
        if self.interrupted:
            return self.interrupted
        return self.person.tick(state, t_s)

    def _tell(self, t_s):
        if self._aligned:
            return
        if t_s >= self.align_end_s:
            self._aligned = True
            self.say(f"alignment over at t = {t_s:.1f} s: the controls are yours")
        elif t_s >= self._next_countdown_s:
            self.say(
                f"aligning: {self.align_end_s - t_s:.0f} s left with the brakes held and the "
                "engines idle; your controls wait for the end"
            )
            self._next_countdown_s += COUNTDOWN_EVERY_S


def check_live(pilot, fgfs, speed):
    """InputError unless the pilot, FlightGear address and speed make a live flight; returns
    the speed, checked."""
    if pilot not in PILOTS:
        raise InputError(Parameter("pilot"), f"{pilot!r}: expected one of {', '.join(PILOTS)}")
    if pilot == "fgfs" and fgfs is None:
        raise InputError(
            Parameter("pilot"),
            f"fgfs flies from FlightGear's cockpit: give {named('fgfs')} [HOST:]PORT",
        )
    if pilot == "scripted" and fgfs is None:
        raise InputError(
            Parameter("speed"),
            f"a scripted flight is paced only to show it: give {named('fgfs')} [HOST:]PORT",
        )
    if pilot == "keyboard" and not (sys.stdin.isatty() and sys.stdout.isatty()):
        raise InputError(
            Parameter("pilot"), "keyboard draws its panel on a terminal; run it in one"
        )
    if pilot == "keyboard":
        keyboard.check_terminal()
    return pacing.check_speed(speed)


def fly_live(
    scenario,
    *,
    duration_s=None,
    fgfs=None,
    speed=1.0,
    pilot="scripted",
    say=print,
    controls_lost_s=cockpit.CONTROLS_LOST_S,
):
    """Fly a scenario in real time, shown in FlightGear and/or flown by a person: the live
    session's pilot and stream around flight.fly (app.fly checks, flies and writes).

    Parameters
    ----------
    scenario : flight.scenario.Scenario
        Aircraft, start, settling and alignment (the phases are the scripted pilot's).
    duration_s : float or None
        End this many seconds after the alignment.
    fgfs : str or None
        ``[HOST:]PORT`` where FlightGear reads its FDM packets (None: no FlightGear).
    speed : float
        Times real time (pacing.MIN_SPEED to pacing.MAX_SPEED).
    pilot : str
        "scripted" (needs fgfs), "fgfs" (FlightGear's cockpit, needs fgfs) or "keyboard".
    say : callable
        Prints a line for the person (the fgfs command line, the alignment's countdown).
    controls_lost_s : float
        FlightGear silent this long (wall time) has quit or fallen: a pilot=fgfs flight
        pauses until it answers again.

    Returns
    -------
    flight.fly.Flight
    """
    speed = check_live(pilot, fgfs, speed)
    address = None if fgfs is None else link.parse_address(fgfs)
    receiver = link.ControlsReceiver(address) if pilot == "fgfs" else None
    sender = None if address is None else link.FdmSender(address)
    try:
        if address is not None:
            command = link.fgfs_command(
                scenario.aircraft.flightgear_aircraft,
                address,
                scenario.start,
                controls=pilot == "fgfs",
            )
            say(f"showing the flight in FlightGear at {address}, {speed:g} times real time;")
            say(f"start FlightGear with:\n  {link.shown_command(command)}\n{link.NO_GPU_HINT}")
        if pilot == "keyboard":
            title = f"{scenario.name} ({scenario.aircraft.name}), flown from the keyboard"
            return keyboard.with_panel(
                title,
                scenario.settle_s + scenario.align_s,
                lambda panel: _fly(
                    scenario, duration_s, LiveFlight(scenario, speed, sender, panel, say)
                ),
            )
        person = None
        if receiver is not None:
            person = cockpit.FlightGearCockpit(
                receiver, controls_lost_s, restart=link.shown_command(command)
            )
        return _fly(scenario, duration_s, LiveFlight(scenario, speed, sender, person, say))
    finally:
        if sender is not None:
            sender.close()
        if receiver is not None:
            receiver.close()
            if receiver.non_finite:
                say(
                    f"dropped {receiver.non_finite} controls packets of FlightGear with NaN or "
                    "infinite fields"
                )


def _fly(scenario, duration_s, live):
    """flight.fly with ``live``; a person's Ctrl-C or a SIGTERM (a closed terminal, a
    ``kill``) ends the run (kept) instead of raising."""
    if live.person is None:
        return flying.fly(scenario, duration_s=duration_s, live=live)

    def interrupt(signum, frame):
        live.interrupted = "Ctrl-C" if signum == signal.SIGINT else signal.Signals(signum).name

    previous = {n: signal.signal(n, interrupt) for n in (signal.SIGINT, signal.SIGTERM)}
    try:
        return flying.fly(scenario, duration_s=duration_s, live=live)
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
