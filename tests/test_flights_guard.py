"""The flight cache's guard (tests/flights.py): a test that asks for a flight without the
xdist_group mark of its scenario is refused before JSBSim flies (every other test that flies
carries its mark, or the suite would fail here)."""

import flights
import pytest


def test_a_flight_without_its_group_mark_is_refused():
    with pytest.raises(flights.MissingGroupMark, match=r"xdist_group\('takeoff'\)"):
        flights.flown("takeoff")


@pytest.mark.xdist_group("stationary-guard")
def test_another_group_mark_is_not_the_flight_s():
    with pytest.raises(flights.MissingGroupMark):
        flights.flown("climb")
