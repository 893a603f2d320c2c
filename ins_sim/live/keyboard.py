"""Flying by hand without FlightGear: a terminal control panel (curses) modelled on the
practicum's (section 4.1): thrust in percent; elevator, aileron and rudder as a percentage of
their travel with the surface's deflection in degrees beside it (JSBSim's, Fdm.cockpit);
brakes, flaps, gear; and the instruments a student flies by: pitch, bank, heading,
airspeed, altitude, vertical speed, with a warning above 15 deg of pitch.

A key moves a control one step and the control stays there (a terminal tells when a key is
pressed, not when it is let go): for the manual's short 1-3 s elevator inputs press, count,
then press the opposite key or ``c``. The panel redraws and reads the keys every REFRESH_S
of wall time.
"""

import contextlib
import curses
import math
import os
import sys
import termios
import time

from ins_sim.exceptions import InputError, Parameter
from ins_sim.flight.hand import Controls
from ins_sim.flight.jsbsim_fdm import FIELD

STEPS = 20
"""One key press moves the stick, the pedals or the thrust 1/STEPS of full travel (5 %); a
control is kept as a count of steps, so that three presses give exactly -3/20."""
FLAP_STEPS = 4
PITCH_WARNING_DEG = 15.0
"""The manual: never more than 15 deg of pitch."""
REFRESH_S = 0.1
KEYS = (
    ("Up / Down", "elevator: stick forward (nose down) / back (nose up)"),
    ("Left / Right", "aileron: roll left / right"),
    ("z / x", "rudder: yaw left / right"),
    ("c", "centre stick and pedals"),
    ("+ / - (PgUp / PgDn)", "thrust up / down"),
    ("b", "brakes on / off"),
    ("f / v", "flaps down / up"),
    ("g", "gear down / up"),
    ("q", "end the run here (it is kept)"),
)
"""The keys, as the panel lists them."""


LIMITS = {
    "elevator": STEPS,
    "aileron": STEPS,
    "rudder": STEPS,
    "throttle": STEPS,
    "flaps": FLAP_STEPS,
}
"""Steps of full travel of each control; the stick and pedals go as far the other way."""
MOVES = {
    curses.KEY_UP: ("elevator", 1),
    curses.KEY_DOWN: ("elevator", -1),
    curses.KEY_RIGHT: ("aileron", 1),
    curses.KEY_LEFT: ("aileron", -1),
    ord("z"): ("rudder", 1),
    ord("x"): ("rudder", -1),
    ord("+"): ("throttle", 1),
    ord("="): ("throttle", 1),
    curses.KEY_PPAGE: ("throttle", 1),
    ord("-"): ("throttle", -1),
    curses.KEY_NPAGE: ("throttle", -1),
    ord("f"): ("flaps", 1),
    ord("v"): ("flaps", -1),
}
"""Key -> (control, steps) in the flight model's signs (flight.hand.Controls)."""


class KeyboardPanel:
    """The panel on a curses ``screen`` for a flight whose alignment ends at align_end_s."""

    name = "keyboard"

    def __init__(self, screen, title, align_end_s, clock=time.monotonic):
        self.screen = screen
        self.title = title
        self.align_end_s = align_end_s
        self.clock = clock
        self.steps = dict.fromkeys(LIMITS, 0)
        self.brakes_on = True
        self.gear_down = True
        self.message = ""
        self.fdm = None
        self._drawn_s = None

    def setting(self, name):
        """A control's setting, a fraction of its full travel."""
        return self.steps[name] / LIMITS[name]

    def begin(self, fdm, send_state, stopped, say, resumed):
        """Nothing to wait for: the panel is there (the cockpit's callables unused)."""
        self.fdm = fdm

    def say(self, text):
        """Show a message on the panel's last line."""
        self.message = text

    def controls(self):
        """The panel's controls (flight.hand.Controls)."""
        return Controls(
            elevator=self.setting("elevator"),
            aileron=self.setting("aileron"),
            rudder=self.setting("rudder"),
            throttle=self.setting("throttle"),
            brakes=1.0 if self.brakes_on else 0.0,
            flaps=self.setting("flaps"),
            gear_down=self.gear_down,
        )

    def tick(self, state, t_s):
        """Every REFRESH_S: read the keys, redraw; the reason to end the run if ``q``."""
        now = self.clock()
        if self._drawn_s is not None and now - self._drawn_s < REFRESH_S:
            return None
        self._drawn_s = now
        while True:
            key = self.screen.getch()
            if key == -1:
                break
            if key in (ord("q"), ord("Q")):
                return "the pilot pressed q"
            self.press(key)
        self._draw(state, t_s)
        return None

    def press(self, key):
        """Act on one key (a curses key code)."""
        if key in MOVES:
            name, step = MOVES[key]
            low = 0 if name in ("throttle", "flaps") else -LIMITS[name]
            self.steps[name] = min(max(self.steps[name] + step, low), LIMITS[name])
        elif key == ord("c"):
            self.steps.update(elevator=0, aileron=0, rudder=0)
        elif key == ord("b"):
            self.brakes_on = not self.brakes_on
        elif key == ord("g"):
            self.gear_down = not self.gear_down

    def lines(self, state, t_s):
        """The panel's text, line by line (with a flag: draw it highlighted)."""
        s, f = state, FIELD
        cockpit = self.fdm.cockpit() if self.fdm is not None else {}
        pitch = math.degrees(s[f["theta_rad"]])
        heading = math.degrees(-s[f["psi_rad"]]) % 360.0
        vc = s[f["vc_mps"]]
        left = self.align_end_s - t_s
        if left > 0.0:
            status = f"ALIGNING: {left:5.1f} s left; brakes held, engines idle, keys wait"
        else:
            status = "FLYING: the controls are yours" + (
                "" if s[f["wow"]] > 0.5 else "  (airborne)"
            )

        def surface(name, deg_key, sense):
            return (
                f"{name:<9}{self.setting(name) * 100:+5.0f} %  "
                f"({cockpit.get(deg_key, 0.0):+5.1f} deg) {sense}",
                False,
            )

        out = [
            (f"ins_sim  {self.title}   t = {t_s:8.1f} s", False),
            (status, left > 0.0),
            ("-" * 64, False),
            (f"pitch   {pitch:+6.1f} deg     airspeed        {vc:6.1f} m/s", False),
            (
                f"bank    {math.degrees(s[f['gamma_rad']]):+6.1f} deg     altitude        "
                f"{s[f['alt_m']]:6.1f} m  ({s[f['h_agl_m']]:.1f} m above the ground)",
                False,
            ),
            (
                f"heading {heading:6.1f} deg     vertical speed  {s[f['v_up_mps']]:+6.1f} m/s",
                False,
            ),
            (
                f"WARNING: PITCH {pitch:+.1f} DEG, ABOVE {PITCH_WARNING_DEG:g} DEG"
                if abs(pitch) > PITCH_WARNING_DEG
                else "",
                True,
            ),
            ("-" * 64, False),
            (
                f"thrust  {self.setting('throttle') * 100:5.0f} %   "
                f"brakes {'ON ' if self.brakes_on else 'off'}   "
                f"flaps {self.setting('flaps') * 100:3.0f} % "
                f"({cockpit.get('flaps_deg', 0.0):.1f} deg)"
                f"   gear {'down' if self.gear_down else 'up'}",
                False,
            ),
            surface("elevator", "elevator_deg", "(+ nose down)"),
            surface("aileron", "aileron_deg", "(+ roll right)"),
            surface("rudder", "rudder_deg", "(+ yaw left)"),
            ("-" * 64, False),
        ]
        out += [(f"{keys:<22}{what}", False) for keys, what in KEYS]
        out.append((self.message, False))
        return out

    def _draw(self, state, t_s):
        screen = self.screen
        screen.erase()
        height, width = screen.getmaxyx()
        for row, (text, bright) in enumerate(self.lines(state, t_s)[: height - 1]):
            try:
                screen.addstr(row, 0, text[: width - 1], curses.A_REVERSE if bright else 0)
            except curses.error:
                pass
        screen.refresh()


def check_terminal():
    """InputError (parameter pilot) unless curses knows the terminal (TERM) well enough to
    draw the panel: an unknown TERM fails in curses' set-up, before anything is flown."""
    term = os.environ.get("TERM", "")
    try:
        curses.setupterm(term or None, sys.stdout.fileno())
    except (curses.error, OSError) as exc:
        raise InputError(
            Parameter("pilot"),
            f"keyboard cannot draw its panel on the terminal TERM={term!r} ({exc}); run it "
            "in a terminal curses knows (TERM=xterm-256color, for one)",
        ) from None


def _no_flow_control():
    """Turn off the terminal's XON/XOFF flow control (IXON) on stdin: Ctrl-S would otherwise
    freeze the panel's output and every key after it, q and Ctrl-C included. curses.endwin
    gives the terminal back as it was."""
    with contextlib.suppress(termios.error, OSError):
        fd = sys.stdin.fileno()
        attrs = termios.tcgetattr(fd)
        attrs[0] &= ~(termios.IXON | termios.IXOFF)
        termios.tcsetattr(fd, termios.TCSANOW, attrs)


def with_panel(title, align_end_s, function):
    """Run function(panel) with a KeyboardPanel on the terminal (curses), which is restored
    however the function ends; flow control is off while it runs (_no_flow_control), and a
    terminal curses cannot start on is one line (check_terminal's)."""

    started = []

    def run(screen):
        started.append(True)
        _no_flow_control()
        screen.nodelay(True)
        screen.keypad(True)
        try:
            curses.curs_set(0)
        except curses.error:
            pass
        return function(KeyboardPanel(screen, title, align_end_s))

    check_terminal()
    try:
        return curses.wrapper(run)
    except curses.error as exc:
        if started:
            raise
        raise InputError(
            Parameter("pilot"), f"keyboard cannot start its panel on this terminal ({exc})"
        ) from None
