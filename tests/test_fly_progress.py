"""``fly``'s progress bar: the expected length of each phase against the closed form of a
coordinated turn, the expected log against the take-off as flown, and a bar that fills."""

import io
import math

import pytest
from flights import SCENARIOS, flown

from ins_sim.cli import progress
from ins_sim.constants import STANDARD_GRAVITY_MPS2
from ins_sim.flight import timeline
from ins_sim.flight.scenario import load_scenario


def test_turns_take_the_time_of_a_coordinated_turn():
    """cruise-1h turns from 246 to 336 deg at 10 deg of bank, then to 156 deg (180 deg) at 12,
    at the 737's 120 m/s: time = angle / (g tan(bank) / V), plus the roll in and out."""
    scenario = load_scenario(SCENARIOS / "cruise-1h.yaml")
    estimates = dict(zip((p.name for p in scenario.phases), timeline.phase_estimates_s(scenario)))
    v = scenario.aircraft.cruise_speed_mps
    for name, angle_deg, bank_deg in (("turn to 336", 90.0, 10.0), ("turn to 156", 180.0, 12.0)):
        rate = STANDARD_GRAVITY_MPS2 * math.tan(math.radians(bank_deg)) / v
        assert estimates[name] == pytest.approx(
            math.radians(angle_deg) / rate + timeline.ROLL_IN_S, rel=1e-12
        )
    assert estimates["leg 1"] == 900.0
    assert estimates["climb to 2000 m"] == pytest.approx((2190.0 - 190.0 - 100.0) / 3.0)


@pytest.mark.xdist_group("takeoff")
def test_the_bar_follows_the_takeoff_and_fills():
    """Fed the calls flight.fly makes (every 5 s of simulated time, the phase begun), the bar
    never runs past its length, expects the take-off's log to within 40 % from the start and
    to 2 % in the last phase, and stands at 100 % of the log's length when closed."""
    flight, _ = flown("takeoff")
    scenario = flight.scenario
    log_s = len(flight.log.t_s) / scenario.imu.rate_hz
    stream = io.StringIO()
    show, close = progress.flight_bar(stream, scenario, delay_s=0.0)
    seen = timeline.Timeline(scenario)
    assert seen.expected_s(scenario.settle_s, 0) == pytest.approx(log_s, rel=0.4)
    starts = [t for _, t in flight.phase_starts]
    t_s, expected = scenario.settle_s + 5.0, []
    while t_s < scenario.settle_s + log_s:
        number = sum(t <= t_s for t in starts)
        show(t_s, flight.phase_starts[max(number - 1, 0)][0], number, len(starts))
        expected.append((t_s - scenario.settle_s, seen.expected_s(t_s, number)))
        t_s += 5.0
    assert all(total >= flown_s for flown_s, total in expected)  # never past its length
    assert expected[-1][1] == pytest.approx(log_s, rel=0.02)  # the level-off's time is known
    close(log_s)
    screen = stream.getvalue().split("\r")[-1]
    assert "100%" in screen and f"{log_s:.0f}/{log_s:.0f} s flown" in screen
