"""Benchmark: the cost of showing a flight in FlightGear (ins_sim.live).

Measures (medians of REPEATS): the time to build one FGNetFDM packet from a flight model's
state (packets.state_packet with Fdm.cockpit), and how fast bikf-circuit flies streamed to a
UDP port on 127.0.0.1 (nobody listening) at the highest speed, against the same flight
without the live session. Target: streaming and pacing cost at most 10 % of the flight's
speed, so that a live flight keeps up with real time by the same margin as a scripted one.
Run: python benchmarks/bench_live.py [--repeats N]
"""

import argparse
import statistics
import time
from pathlib import Path

from ins_sim.flight import fly as flying
from ins_sim.flight.jsbsim_fdm import Fdm
from ins_sim.flight.scenario import load_scenario
from ins_sim.live import link, pacing, packets
from ins_sim.live.session import LiveFlight

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "bikf-circuit.yaml"
DURATION_S = 60.0
PORT = 47321
TARGET_OVERHEAD = 0.10


def _packet_us(n=20000):
    fdm = Fdm("c172p")
    fdm.start(63.985, -22.592, 46.6, 270.0, 1.329, 2.43)
    fdm.run(400)
    state = fdm.read()
    t0 = time.perf_counter()
    for _ in range(n):
        packets.state_packet(state, state, 0.01, fdm.engines, fdm.cockpit())
    return (time.perf_counter() - t0) / n * 1e6


def _flight_s(scenario, live):
    t0 = time.perf_counter()
    flying.fly(scenario, duration_s=DURATION_S, live=live)
    return time.perf_counter() - t0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="number of runs (default 3)")
    args = parser.parse_args()
    scenario = load_scenario(SCENARIO)
    sim_s = scenario.settle_s + scenario.align_s + DURATION_S
    packet = statistics.median(_packet_us() for _ in range(args.repeats))
    print(f"one FGNetFDM packet from a state: {packet:.1f} us (median of {args.repeats})")
    address = link.parse_address(f"127.0.0.1:{PORT}")
    plain, live = [], []
    for _ in range(args.repeats):
        plain.append(_flight_s(scenario, None))
        sender = link.FdmSender(address)
        live.append(
            _flight_s(scenario, LiveFlight(scenario, pacing.MAX_SPEED, sender, None, print))
        )
        sender.close()
    p, q = statistics.median(plain), statistics.median(live)
    every = pacing.samples_per_packet(scenario.imu.rate_hz, pacing.MAX_SPEED)
    print(
        f"bikf-circuit, {sim_s:.0f} s simulated: {p:.2f} s plain ({sim_s / p:.0f}x real time), "
        f"{q:.2f} s streamed at --speed {pacing.MAX_SPEED:g} (a packet every {every} samples; "
        f"{sim_s / q:.0f}x); medians of {args.repeats}"
    )
    overhead = q / p - 1.0
    print(
        f"  streaming overhead {overhead * 100:.1f} % (target at most {TARGET_OVERHEAD * 100:.0f} "
        f"%): {'met' if overhead <= TARGET_OVERHEAD else 'NOT met'}"
    )
    samples = int((scenario.align_s + DURATION_S) * scenario.imu.rate_hz)
    per_sample_us = (q - p) / samples * 1e6
    print(f"  {per_sample_us:.1f} us of live session per 10 ms sample")


if __name__ == "__main__":
    main()
