"""Stand-ins for the pilots' tests without JSBSim: a flight model that records the commands it
is given, and states made by hand (SI, jsbsim_fdm.FIELDS order)."""

from ins_sim.flight.jsbsim_fdm import FIELD, FIELDS


class RecordingFdm:
    """Keeps the last command of each kind."""

    def __init__(self):
        self.last = {}

    def controls(self, elevator, aileron, rudder):
        self.last.update(elevator=elevator, aileron=aileron, rudder=rudder)

    def throttle(self, fraction):
        self.last["throttle"] = fraction

    def brakes(self, fraction):
        self.last["brakes"] = fraction

    def flaps(self, fraction):
        self.last["flaps"] = fraction

    def gear(self, down):
        self.last["gear_down"] = down


def state(**values):
    """A state of zeros but for ``values`` ({FIELDS name: value})."""
    s = [0.0] * len(FIELDS)
    for name, value in values.items():
        s[FIELD[name]] = value
    return s
