"""FlightGear as the cockpit: the person flies with FlightGear's keyboard, joystick or mouse,
FlightGear sends its controls back (FGNetCtrls, native.read_ctrls), and they become the
flight model's (flight.hand.Controls).

Signs (docs/flightgear.md): FlightGear's elevator, aileron, throttle and flaps are JSBSim's
commands as they are; its rudder is positive for the right pedal, JSBSim's for a yaw to the
left, so it changes sign (FlightGear's own JSBSim interface does the same). The brakes are
the strongest of the left pedal, the right pedal and the parking brake, on every wheel.

Before the flight starts the cockpit waits for FlightGear's first controls packet, while the
aircraft's settled state goes to FlightGear every WAIT_PACKET_S, so that it shows the aircraft
on its runway from its first frame. During the flight, FlightGear silent for ``lost_s`` of
wall time has quit or fallen (fgfs without a graphics card can crash, docs/flightgear.md): the
flight pauses there, its clock held (no sample is flown, so the run's bytes are those of a
flight without the pause), the held state still sent so that a restarted FlightGear shows the
aircraft where it is, until FlightGear's controls come again; Ctrl-C or SIGTERM while paused
ends the run, kept. After a pause the flight goes on with the controls it had when it paused
until one of FlightGear's changes: a restarted fgfs sends its own start (throttle closed,
parking brake set), which would otherwise cut the engine of an aircraft in the air.
"""

import time

from ins_sim.flight.hand import Controls

CONTROLS_LOST_S = 10.0
"""FlightGear silent this long has quit or fallen (it sends at its frame rate, which drops to
one frame a second or less while it loads scenery in software rendering)."""
WAIT_PACKET_S = 0.02
"""Interval of the packets of the settled aircraft while waiting for FlightGear."""
WAIT_MESSAGE_EVERY_S = 15.0


def controls_of(net):
    """flight.hand.Controls of FlightGear's controls ``net`` (native.NetControls)."""
    return Controls(
        elevator=net.elevator,
        aileron=net.aileron,
        rudder=-net.rudder,
        throttle=net.throttle,
        brakes=max(net.brake_left, net.brake_right, net.brake_parking),
        flaps=net.flaps,
        gear_down=net.gear_down,
    )


class FlightGearCockpit:
    """The person's controls from FlightGear (a link.ControlsReceiver); ``lost_s`` of silence
    pauses the flight until FlightGear answers again (``restart``: the fgfs command line to
    show then)."""

    name = "fgfs"

    def __init__(self, receiver, lost_s=CONTROLS_LOST_S, clock=time.monotonic, restart=None):
        self.receiver = receiver
        self.lost_s = lost_s
        self.clock = clock
        self.restart = restart
        self._last_packet_s = None
        self._controls = Controls()
        self._held = self._answered = None  # the controls held after a pause, and FlightGear's
        self._send_state = self._stopped = self._say = self._resumed = None

    def begin(self, fdm, send_state, stopped, say, resumed):
        """Wait for FlightGear's first controls, calling send_state() every WAIT_PACKET_S;
        KeyboardInterrupt if ``stopped()`` (Ctrl-C, SIGTERM) first: the command exits 130 with
        nothing written. The callables serve the pauses too; ``resumed()`` after one (the
        pacing starts again). ``fdm`` is not needed here."""
        self._send_state, self._stopped, self._say = send_state, stopped, say
        self._resumed = resumed
        address = self.receiver.address
        say(
            f"waiting for FlightGear's controls on {address.local}:{address.controls_port} "
            "(start fgfs as above)"
        )
        if self._wait("still waiting for FlightGear's controls"):
            raise KeyboardInterrupt  # Ctrl-C or SIGTERM before any flight: nothing to keep
        say("FlightGear answered")

    def _wait(self, still):
        """Send the held state every WAIT_PACKET_S until FlightGear's controls come (taken,
        None returned) or ``stopped()`` says why not (returned); ``still`` said every
        WAIT_MESSAGE_EVERY_S."""
        told_s = self.clock()
        while not self.receiver.poll():
            stop = self._stopped()
            if stop:
                return stop
            self._send_state()
            time.sleep(WAIT_PACKET_S)
            if self.clock() - told_s >= WAIT_MESSAGE_EVERY_S:
                self._say(still)
                told_s = self.clock()
        self._last_packet_s = self.clock()
        self._controls = controls_of(self.receiver.latest)
        return None

    def controls(self):
        """The person's latest controls (flight.hand.Controls): those held since a pause until
        FlightGear's change."""
        return self._controls if self._held is None else self._held

    def tick(self, state, t_s):
        """Read FlightGear's packets, pausing while it is silent; the reason to end the run
        (Ctrl-C or SIGTERM during a pause) or None."""
        now = self.clock()
        if self.receiver.poll():
            self._last_packet_s = now
            self._controls = controls_of(self.receiver.latest)
            if self._held is not None and self._controls != self._answered:
                self._held = None  # the person moved a control: FlightGear's from now on
        elif now - self._last_packet_s > self.lost_s:
            return self._pause(t_s)
        return None

    def _pause(self, t_s):
        """Hold the flight at t_s until FlightGear's controls come again."""
        say = self._say
        say(
            f"FlightGear sent no controls for {self.lost_s:g} s: the flight is paused at "
            f"t = {t_s:.1f} s, the run kept; restart FlightGear"
            + (f" with\n  {self.restart}" if self.restart else "")
            + "\nand the flight goes on; Ctrl-C ends it here, kept"
        )
        since_s = self.clock()
        held = self.controls()
        stop = self._wait(f"paused at t = {t_s:.1f} s: still waiting for FlightGear's controls")
        if stop:
            return stop
        self._resumed()
        if self._controls != held:
            self._held, self._answered = held, self._controls
        say(
            f"FlightGear answered after {self._last_packet_s - since_s:.0f} s: the flight goes "
            f"on from t = {t_s:.1f} s"
            + (
                ", with the controls it had until you move one in FlightGear"
                if self._held is not None
                else ""
            )
        )
        return None
