"""Outside altitude for the vertical channel (the manual's task 4.3, "dynamic equations" 1):
the baro-inertial loops ``baro2`` and ``baro3``, their gains and closed forms. The altimeter
that feeds them is sensors.altimeter.

The free channel (``free``, the manual's) integrates h' = V3, V3' = ... + g3(h) + f3. Normal
gravity falls with height by 2 g_e/a per metre (eq. 2.1), so a height error obeys
dh'' = omega_v^2 dh + b with omega_v^2 = 2 g_e/a: a vertical accelerometer bias b grows as
dh(t) = b/omega_v^2 (cosh(omega_v t) - 1), time constant sqrt(a/(2 g_e)) ~ 571 s.

The loops mix an altimeter height h_a into the channel through the difference e = h - h_a
(the classic third-order baro-inertial loop: Widnall and Sinha, "Optimizing the gains of the
baro-inertial vertical channel", AIAA J. Guidance and Control 3(2), 1980, 172-178):

    h'  = V3 - k1 e
    V3' = (the manual's right-hand side) - k2 e - c
    c'  = k3 e          (baro3 only: c estimates the vertical accelerometer bias)

so that the error of the loop obeys, for a step bias b (Laplace variable s),
baro2: (s^2 + k1 s + k2 - omega_v^2) dh = b/s,
baro3: (s^3 + k1 s^2 + (k2 - omega_v^2) s + k3) dh = b.
The gains here are not the paper's optimum: we place every root of the characteristic
polynomial at -1/T, i.e. choose it as (s + 1/T)^2 or (s + 1/T)^3:

    baro2: k1 = 2/T, k2 = 1/T^2 + omega_v^2
    baro3: k1 = 3/T, k2 = 3/T^2 + omega_v^2, k3 = 1/T^3

Then a bias b gives dh(t) = b T^2 (1 - (1 + t/T) exp(-t/T)) with baro2 (settling at b T^2)
and dh(t) = b t^2 exp(-t/T)/2 with baro3 (at most 2 b T^2/e^2, at t = 2T, then back to zero).
From the altimeter's error n to dh the loops pass H(s) = (k1 s + k2)/(s + 1/T)^2 (baro2) or
(k1 s^2 + k2 s + k3)/(s + 1/T)^3 (baro3): an altimeter bias passes whole with baro3 and
times 1 + omega_v^2 T^2 with baro2. omega_v^2 is that of the manual's gravity; with another
gravity model the roots move by its relative difference in gradient (< 1 %).
"""

import math

import numpy as np

from ins_sim.constants import BARO_LOOP_TIME_S, HELMERT_GE_MPS2, WGS84_A_M
from ins_sim.nav.config import Vertical

VERTICAL_RATE2_RADPS2 = 2.0 * HELMERT_GE_MPS2 / WGS84_A_M
"""omega_v^2 = 2 g_e/a, the vertical gradient of the manual's gravity (eq. 2.1), 1/s^2."""
VERTICAL_RATE_RADPS = math.sqrt(VERTICAL_RATE2_RADPS2)
"""omega_v, the growth rate of the free channel: 1/omega_v = sqrt(a/(2 g_e)) ~ 571 s."""


def loop_gains(mode, time_s=BARO_LOOP_TIME_S):
    """(k1, k2, k3) of a vertical mode (nav.config.Vertical or its label) with all roots at
    -1/time_s; zeros for the free channel."""
    mode = Vertical.of(mode, "vertical")
    if mode == Vertical.BARO2:
        return 2.0 / time_s, 1.0 / time_s**2 + VERTICAL_RATE2_RADPS2, 0.0
    if mode == Vertical.BARO3:
        return 3.0 / time_s, 3.0 / time_s**2 + VERTICAL_RATE2_RADPS2, 1.0 / time_s**3
    return 0.0, 0.0, 0.0


def free_error_m(bias_mps2, t_s):
    """Height error of the free channel under a vertical bias: b/omega_v^2 (cosh(omega_v t) - 1)."""
    return (
        bias_mps2 / VERTICAL_RATE2_RADPS2 * (np.cosh(VERTICAL_RATE_RADPS * np.asarray(t_s)) - 1.0)
    )


def loop_error_m(mode, bias_mps2, t_s, time_s=BARO_LOOP_TIME_S):
    """Height error (m) of a vertical mode (nav.config.Vertical or its label) under a vertical
    bias entering at t = 0, from the closed forms above (free_error_m for the free channel)."""
    mode = Vertical.of(mode, "vertical")
    t = np.asarray(t_s, dtype=float)
    if mode == Vertical.BARO2:
        return bias_mps2 * time_s**2 * (1.0 - (1.0 + t / time_s) * np.exp(-t / time_s))
    if mode == Vertical.BARO3:
        return bias_mps2 * t**2 * np.exp(-t / time_s) / 2.0
    return free_error_m(bias_mps2, t)
