"""FGNetFDM packets of what ins_sim flies and records: a flight model's state as ``fly``
reads it (jsbsim_fdm.FIELDS and Fdm.cockpit) and the rows of a truth or navigation table
(tables.NAV_COLUMNS).

From the manual's conventions to FlightGear's (docs/flightgear.md): the true heading is the
aviation one, clockwise from North (psi_FG = -psi, in [0, 2 pi)); roll and pitch are the
manual's gamma and theta; velocities go North, East, Down in ft/s; the calibrated airspeed in
knots; the specific force in body axes X nose, Y right wing, Z down (f_X = f_z2, f_Y = f_z1,
f_Z = -f_z3) in ft/s^2; FlightGear's rudder position is positive for the right pedal, the
opposite of JSBSim's. The Euler rates are backward differences over the last sample.
"""

import math

from ins_sim.constants import FT_M, KT_MPS, STANDARD_GRAVITY_MPS2
from ins_sim.flight.jsbsim_fdm import FIELD
from ins_sim.live import native
from ins_sim.nav.attitude import wrap_rad

TWO_PI = 2.0 * math.pi
WHEELS = 3
"""FGNetFDM's gear slots (FG_MAX_WHEELS); every one gets the weight-on-wheels flag."""
MAX_ENGINES = 4
"""FGNetFDM's engine slots (FG_MAX_ENGINES)."""
RUNNING = 2
"""FGNetFDM's engine state ``running``."""


def fdm_values(
    lat_rad,
    lon_rad,
    alt_m,
    angles_rad,
    v_enu_mps,
    *,
    rates_radps=(0.0, 0.0, 0.0),
    vc_mps=None,
    agl_m=native.NO_AGL_M,
    wow=0.0,
    f_z_mps2=None,
    alpha_rad=0.0,
    beta_rad=0.0,
    engines=1,
    cockpit=None,
):
    """FGNetFDM fields (native.fdm_packet) of one state.

    Parameters
    ----------
    lat_rad, lon_rad, alt_m : float
        Geodetic latitude and longitude, height above the ellipsoid.
    angles_rad : (3,) psi, theta, gamma
        The manual's angles (psi counted toward West).
    v_enu_mps : (3,) East, North, Up velocity.
    rates_radps : (3,) d psi/dt, d theta/dt, d gamma/dt
        Rates of the manual's angles.
    vc_mps : float or None
        Calibrated airspeed; None: the speed over the ground (the flights have no wind).
    agl_m : float
        Height above the ground (native.NO_AGL_M: FlightGear takes its own).
    wow : float
        1 with the wheels on the ground.
    f_z_mps2 : (3,) or None
        Specific force in instrument axes z1, z2, z3; None: that of the aircraft at rest
        in this attitude (gravity alone).
    alpha_rad, beta_rad : float
        Angle of attack and sideslip.
    engines : int
        Number of running engines.
    cockpit : dict or None
        jsbsim_fdm.Fdm.cockpit() (surface positions, engine speed); None: all zero.

    Returns
    -------
    dict
    """
    psi, theta, gamma = angles_rad
    v_east, v_north, v_up = v_enu_mps
    if f_z_mps2 is None:
        g = STANDARD_GRAVITY_MPS2
        f_z_mps2 = (
            -g * math.sin(gamma) * math.cos(theta),
            g * math.sin(theta),
            g * math.cos(gamma) * math.cos(theta),
        )
    speed_mps = math.sqrt(v_east * v_east + v_north * v_north + v_up * v_up)
    c = cockpit or {}
    n = min(int(engines), MAX_ENGINES)
    rudder = -c.get("rudder", 0.0)
    return {
        "longitude": lon_rad,
        "latitude": lat_rad,
        "altitude": alt_m,
        "agl": agl_m,
        "phi": gamma,
        "theta": theta,
        "psi": (-psi) % TWO_PI,
        "alpha": alpha_rad,
        "beta": beta_rad,
        "phidot": rates_radps[2],
        "thetadot": rates_radps[1],
        "psidot": -rates_radps[0],
        "vcas": (speed_mps if vc_mps is None else vc_mps) / KT_MPS,
        "climb_rate": v_up / FT_M,
        "v_north": v_north / FT_M,
        "v_east": v_east / FT_M,
        "v_down": -v_up / FT_M,
        "v_wind_body_north": v_north / FT_M,
        "v_wind_body_east": v_east / FT_M,
        "v_wind_body_down": -v_up / FT_M,
        "A_X_pilot": f_z_mps2[1] / FT_M,
        "A_Y_pilot": f_z_mps2[0] / FT_M,
        "A_Z_pilot": -f_z_mps2[2] / FT_M,
        "slip_deg": math.degrees(beta_rad),
        "num_engines": n,
        "eng_state": [RUNNING] * n,
        "rpm": [c.get("engine_rpm", 0.0)] * n,
        "num_wheels": WHEELS,
        "wow": [1 if wow > 0.5 else 0] * WHEELS,
        "gear_pos": [c.get("gear", 1.0)] * WHEELS,
        "elevator": c.get("elevator", 0.0),
        "left_flap": c.get("flaps", 0.0),
        "right_flap": c.get("flaps", 0.0),
        "left_aileron": c.get("left_aileron", 0.0),
        "right_aileron": c.get("right_aileron", 0.0),
        "rudder": rudder,
        "nose_wheel": rudder,
    }


PSI, THETA, GAMMA = FIELD["psi_rad"], FIELD["theta_rad"], FIELD["gamma_rad"]


def state_packet(s, previous, dt_s, engines, cockpit):
    """The FGNetFDM packet (bytes) of a flight model's state ``s`` (FIELDS order), the Euler
    rates from ``previous``, the state dt_s earlier (None: zero rates)."""
    f = FIELD
    if previous is None:
        rates = (0.0, 0.0, 0.0)
    else:
        rates = (
            wrap_rad(s[PSI] - previous[PSI]) / dt_s,
            (s[THETA] - previous[THETA]) / dt_s,
            wrap_rad(s[GAMMA] - previous[GAMMA]) / dt_s,
        )
    mass = s[f["mass_kg"]]
    return native.fdm_packet(
        fdm_values(
            s[f["lat_rad"]],
            s[f["lon_rad"]],
            s[f["alt_m"]],
            (s[PSI], s[THETA], s[GAMMA]),
            (s[f["v_east_mps"]], s[f["v_north_mps"]], s[f["v_up_mps"]]),
            rates_radps=rates,
            vc_mps=s[f["vc_mps"]],
            agl_m=s[f["h_agl_m"]],
            wow=s[f["wow"]],
            f_z_mps2=(
                s[f["force_z1_n"]] / mass,
                s[f["force_z2_n"]] / mass,
                s[f["force_z3_n"]] / mass,
            ),
            alpha_rad=s[f["alpha_rad"]],
            beta_rad=s[f["beta_rad"]],
            engines=engines,
            cockpit=cockpit,
        )
    )
