"""Real time: a loop held to the wall clock times ``speed``, and how many samples lie between
two packets to FlightGear.

Sample time t_s is due at wall time w0 + (t_s - t0) / speed, (t0, w0) the first sample's;
the loop sleeps until each sample is due and never skips one (a machine too slow for the
speed falls behind, it does not drop physics). One packet goes out every
``samples_per_packet`` samples, the fewest that keep the rate at or below MAX_PACKETS_HZ:
n = ceil(rate_hz speed / 60) gives 100 speed / n packets per second, within 30-60 for any
speed of 0.3 or more (docs/flightgear.md).
"""

import math
import time

from ins_sim.exceptions import InputError, Parameter

SPEED = Parameter("speed")
"""The parameter a pace comes from, for messages."""
MAX_PACKETS_HZ = 60.0
MIN_PACKETS_HZ = 30.0
MIN_SPEED = 0.3
"""Below this the 100 Hz log gives FlightGear fewer than MIN_PACKETS_HZ packets a second."""
MAX_SPEED = 1000.0


def check_speed(speed, where=SPEED):
    """``speed`` as a float if it is a number from MIN_SPEED to MAX_SPEED; else InputError."""
    if isinstance(speed, bool) or not isinstance(speed, (int, float)) or speed != speed:
        raise InputError(where, f"expected a number, found {speed!r}")
    if not MIN_SPEED <= speed <= MAX_SPEED:
        raise InputError(
            where,
            f"{speed:g}: expected {MIN_SPEED:g} to {MAX_SPEED:g} times real time (below "
            f"{MIN_SPEED:g} FlightGear would get fewer than {MIN_PACKETS_HZ:g} packets a second)",
        )
    return float(speed)


def samples_per_packet(rate_hz, speed):
    """Samples of a ``rate_hz`` log between two packets at ``speed`` times real time."""
    return max(1, math.ceil(rate_hz * speed / MAX_PACKETS_HZ - 1e-9))


class Pacer:
    """Holds a loop to real time times ``speed``; ``clock`` and ``sleep`` are time's."""

    def __init__(self, speed, clock=time.perf_counter, sleep=time.sleep):
        self.speed = speed
        self.clock = clock
        self.sleep = sleep
        self.t0_s = None
        self.wall0_s = None

    def restart(self):
        """Take the next sample as the origin again (after a pause: no catching up)."""
        self.t0_s = self.wall0_s = None

    def wait(self, t_s):
        """Sleep until sample time t_s is due; the first call sets the origin. Returns how
        late t_s is, s of wall time (0 or more)."""
        now = self.clock()
        if self.t0_s is None:
            self.t0_s, self.wall0_s = t_s, now
            return 0.0
        ahead = self.wall0_s + (t_s - self.t0_s) / self.speed - now
        if ahead > 0.0:
            self.sleep(ahead)
            return 0.0
        return -ahead
