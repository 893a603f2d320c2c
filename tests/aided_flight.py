"""A synthetic flight for the aided navigator's tests: a level aircraft at 60 m/s, heading
North, in S-turns of 3 deg/s with a slow speed change, over one latitude (LAT_DEG).

The ideal log is written from the designed motion (the instrument frame level, turned by the
heading psi about Up, so that L = turns(psi, 0, 0) and the relative rate is (0, 0, psi')):
omega_z = L (u_x + Omega_x) + (0, 0, psi'), f_z = L (a - g_x - V x (Omega_x + 2 u_x)) (eq.
3.14 solved for f), at the interval's middle. The truth is that log navigated by the precise
method without errors: whatever the small difference from the design, truth and log agree
to the navigator's own error (micrometres), far below the sensor errors the filter meets.
The sensor errors are the package's model (sensors.error_model) and the fixes its GNSS
simulation (flight.gnss), so the Monte Carlo meets what a user's run meets."""

import functools
import math

import numpy as np
import pandas as pd
from synth import EARTH_RATE_RADPS, helmert_g, turns

from ins_sim.files.imu_log import ImuLog
from ins_sim.files.tables import NAV_COLUMNS
from ins_sim.nav.earth import radii_m
from ins_sim.nav.precise import run_precise_kernel

LAT_DEG, LON_DEG, ALT_M = 55.7, 37.6, 1000.0
RATE_HZ = 100.0
SPEED_MPS = 60.0
TURN_DPS = 3.0


def _design(t):
    """Aviation heading a (rad), its rate, speed V and its rate at times t."""
    # S-turns: 40 s straight, 60 s left, 40 s straight, 60 s right (period 200 s), smooth
    # by a raised cosine over 5 s at each change of the turn rate
    period = 200.0
    phase = np.mod(t, period)
    rate = np.zeros_like(t)
    for start, sign in ((40.0, 1.0), (140.0, -1.0)):
        x = phase - start
        ramp = np.clip(x / 5.0, 0.0, 1.0)
        down = np.clip((x - 55.0) / 5.0, 0.0, 1.0)
        w = 0.5 * (1 - np.cos(np.pi * ramp)) - 0.5 * (1 - np.cos(np.pi * down))
        rate += sign * np.radians(TURN_DPS) * w * ((x >= 0) & (x <= 60.0))
    return rate


@functools.lru_cache(maxsize=4)
def flight(duration_s, rate_hz=RATE_HZ):
    """(ideal ImuLog, truth DataFrame of NAV_COLUMNS) of the designed flight."""
    n = int(round(duration_s * rate_hz))
    h = 1.0 / rate_hz
    fine = np.arange(2 * n + 1) * (0.5 * h)
    rate = _design(fine)
    heading = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * 0.5 * h)])
    speed = SPEED_MPS + 5.0 * np.sin(2 * np.pi * fine / 300.0)
    d_speed = 5.0 * 2 * np.pi / 300.0 * np.cos(2 * np.pi * fine / 300.0)
    mid = slice(1, 2 * n, 2)
    a, a_dot, V, V_dot = heading[mid], rate[mid], speed[mid], d_speed[mid]
    v = np.stack([V * np.sin(a), V * np.cos(a), 0 * a], -1)
    acc = np.stack(
        [
            V_dot * np.sin(a) + V * a_dot * np.cos(a),
            V_dot * np.cos(a) - V * a_dot * np.sin(a),
            0 * a,
        ],
        -1,
    )
    lat = math.radians(LAT_DEG)
    r_east, r_north = radii_m(lat)
    u_x = EARTH_RATE_RADPS * np.array([0.0, math.cos(lat), math.sin(lat)])
    transport = np.stack(
        [
            -v[:, 1] / (r_north + ALT_M),
            v[:, 0] / (r_east + ALT_M),
            v[:, 0] * math.tan(lat) / (r_east + ALT_M),
        ],
        -1,
    )
    g_x = np.array([0.0, 0.0, -helmert_g(lat, ALT_M)])
    L = np.stack([turns(-x, 0.0, 0.0) for x in a])
    omega = np.einsum("nij,nj->ni", L, u_x + transport)
    omega[:, 2] += -a_dot
    f_x = acc - g_x - np.cross(v, transport + 2 * u_x)
    f = np.einsum("nij,nj->ni", L, f_x)
    t_s = np.round(np.arange(n) * h, 6)
    log = ImuLog(t_s=t_s, omega_dps=np.degrees(omega), f_mps2=f)
    L0 = turns(0.0, 0.0, 0.0)
    dt = np.full(n, h)
    states = run_precise_kernel(
        omega,
        f,
        dt,
        L0,
        lat,
        math.radians(LON_DEG),
        ALT_M,
        0,
        v0_enu_mps=(0.0, SPEED_MPS, 0.0),
    )
    table = np.column_stack([t_s, states])
    for angles in (slice(1, 3), slice(7, 10)):
        table[:, angles] = np.degrees(table[:, angles])
    truth = pd.DataFrame(table, columns=list(NAV_COLUMNS))
    return log, truth
