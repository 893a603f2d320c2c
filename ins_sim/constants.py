"""Physical constants, each with its source on its line. Nothing else in the package
writes a physical number by hand."""

import math

# WGS-84 ellipsoid, as given in the manual (section 2) and NIMA TR8350.2, table 3.1.
WGS84_A_M = 6378137.0  # semi-major axis, manual section 2
WGS84_E2 = 6.6943799901413e-3  # first eccentricity squared, manual section 2
WGS84_F = 1.0 / 298.257223563  # flattening, NIMA TR8350.2 table 3.1

# Earth rate of the manual: one turn plus 1/365.25 of a turn per solar day (section 2).
EARTH_RATE_RADPS = 2.0 * math.pi * (1.0 + 1.0 / 365.25) / 86400.0

# Normal gravity of the manual, Helmert's formula with the IPE RAS correction (eq. 2.1).
HELMERT_GE_MPS2 = 9.78030  # g_e, eq. 2.1
HELMERT_BETA1 = 5.302e-3  # beta_1, eq. 2.1
HELMERT_BETA2 = 7e-6  # beta_2, eq. 2.1
HELMERT_DG_MPS2 = 14e-5  # Delta g, eq. 2.1

# WGS-84 Somigliana normal gravity, NIMA TR8350.2 eqs. 4-1 and 4-3, table 3.4.
SOMIGLIANA_GE_MPS2 = 9.7803253359  # normal gravity at the equator, TR8350.2 table 3.4
SOMIGLIANA_K = 0.00193185265241  # Somigliana's constant k, TR8350.2 table 3.4
SOMIGLIANA_M = 0.00344978650684  # m = omega^2 a^2 b / GM, TR8350.2 table 3.4

# The Earth JSBSim flies with (FGInertia.cpp of JSBSim 1.3; docs/algorithms.md), SI units.
JSBSIM_A_M = 6378137.0  # semi-major axis, FGInertia
JSBSIM_B_M = 6356752.3142  # semi-minor axis, FGInertia
JSBSIM_GM_M3PS2 = 3.986004418e14  # gravitational parameter, FGInertia
JSBSIM_J2 = 1.08262982e-3  # second zonal harmonic, FGInertia
JSBSIM_EARTH_RATE_RADPS = 7.292115e-5  # Earth rotation rate, FGInertia
JSBSIM_E2 = 1.0 - (JSBSIM_B_M / JSBSIM_A_M) ** 2

# Unit conversions (exact by definition: NIST SP 811, appendix B).
FT_M = 0.3048  # international foot
LBF_N = 4.4482216152605  # pound-force
SLUG_KG = LBF_N / FT_M  # slug = lbf s^2 / ft
KT_MPS = 1852.0 / 3600.0  # international knot
NMI_M = 1852.0  # international nautical mile
KM_M = 1000.0  # kilometre, SI prefix
DEG_RAD = math.pi / 180.0
ARCMIN_RAD = DEG_RAD / 60.0
ARCSEC_RAD = DEG_RAD / 3600.0
ARCMIN_DEG = 1.0 / 60.0  # minute of arc, by definition
MINUTE_S = 60.0  # minute of time, by definition
HOUR_S = 3600.0
SQRT_HOUR_S = 60.0  # sqrt(3600 s): 1 deg/sqrt(h) = 1/60 deg/sqrt(s)
PPM = 1e-6  # part per million (scale-factor and cross-axis errors)
STANDARD_GRAVITY_MPS2 = 9.80665  # g_n for mg and micro-g data-sheet figures, NIST SP 811 B.8
MG_MPS2 = STANDARD_GRAVITY_MPS2 * 1e-3  # one milli-g

# The practicum's IMU log (manual section 4.2).
IMU_RATE_HZ = 100.0
MAX_FLIGHT_S = 1e6
"""Longest flight or stationary log one may ask for, s (11.6 days)."""

# The baro-aided vertical channel (the navigator's vertical modes baro2 and baro3).
BARO_LOOP_TIME_S = 100.0
"""Time constant of the baro-inertial loops' repeated pole: the loops' characteristic polynomial
is (s + 1/T)^2 or (s + 1/T)^3. 100 s is a chosen design value: slow enough to smooth an
altimeter's metre-level noise, fast against the free channel's sqrt(a/2g) ~ 570 s."""
BARO_TIME_LIMITS_S = (1.0, 1e5)
"""The loops' time constant: no faster than a second (with 100 Hz Euler steps a loop of a
few sample intervals is unstable) and no slower than a day."""

# The flight model (docs/jsbsim.md).
JSBSIM_RATE_HZ = 400.0  # JSBSim's step rate for a 100 Hz log, docs/jsbsim.md
