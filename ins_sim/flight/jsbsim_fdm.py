"""The one module that imports ``jsbsim`` (when a flight model is made, so that reading a
scenario, whose phases use the state's field names, does not load it): its flight model behind
SI units and the manual's axes.

Every quantity crosses from JSBSim into the package here, once, as a scaled property read
(docs/jsbsim.md): feet, knots and slugs become metres, m/s and kg; the geodetic NED velocity
becomes (east, north, up); body rates about X nose, Y right wing, Z down become instrument
axes z1 = Y, z2 = X, z3 = -Z (docs/conventions.md); the aviation heading becomes the manual's psi,
counted toward West (unwrapped: JSBSim gives 0..2pi). ECI vectors keep JSBSim's inertial axes,
which coincide with ECEF at t = 0 (``epa_rad`` is the Earth's rotation angle since then).
Nothing downstream sees a foot or a property name.

The stock models are not used as installed: the 737's ``<input>`` elements open network ports
on all interfaces at ``run_ic()``. ``Fdm`` loads a copy made at run time in a temporary folder
with the top-level ``<input>`` and ``<output>`` elements removed, so a run opens no socket and
writes no file.
"""

import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from ins_sim.constants import FT_M, JSBSIM_RATE_HZ, KT_MPS, LBF_N, SLUG_KG

FIELDS = (
    # (name in SI and the manual's axes, JSBSim property, scale from the property to the name)
    ("lat_rad", "position/lat-geod-rad", 1.0),
    ("lon_rad", "position/long-gc-rad", 1.0),
    ("alt_m", "position/geod-alt-ft", FT_M),
    ("v_east_mps", "velocities/v-east-fps", FT_M),
    ("v_north_mps", "velocities/v-north-fps", FT_M),
    ("v_up_mps", "velocities/v-down-fps", -FT_M),
    ("psi_rad", "attitude/psi-rad", -1.0),
    ("theta_rad", "attitude/theta-rad", 1.0),
    ("gamma_rad", "attitude/phi-rad", 1.0),
    ("omega_z1_radps", "velocities/qi-rad_sec", 1.0),
    ("omega_z2_radps", "velocities/pi-rad_sec", 1.0),
    ("omega_z3_radps", "velocities/ri-rad_sec", -1.0),
    ("rate_z1_radps", "velocities/q-rad_sec", 1.0),
    ("rate_z2_radps", "velocities/p-rad_sec", 1.0),
    ("rate_z3_radps", "velocities/r-rad_sec", -1.0),
    ("r_eci_x_m", "position/eci-x-ft", FT_M),
    ("r_eci_y_m", "position/eci-y-ft", FT_M),
    ("r_eci_z_m", "position/eci-z-ft", FT_M),
    ("v_eci_x_mps", "velocities/eci-x-fps", FT_M),
    ("v_eci_y_mps", "velocities/eci-y-fps", FT_M),
    ("v_eci_z_mps", "velocities/eci-z-fps", FT_M),
    ("epa_rad", "position/epa-rad", 1.0),
    ("force_z1_n", "forces/fby-total-lbs", LBF_N),
    ("force_z2_n", "forces/fbx-total-lbs", LBF_N),
    ("force_z3_n", "forces/fbz-total-lbs", -LBF_N),
    ("mass_kg", "inertia/mass-slugs", SLUG_KG),
    ("vc_mps", "velocities/vc-kts", KT_MPS),
    ("h_agl_m", "position/h-agl-ft", FT_M),
    ("wow", "gear/wow", 1.0),
    ("alpha_rad", "aero/alpha-rad", 1.0),
    ("beta_rad", "aero/beta-rad", 1.0),
)
"""The state read at every sample. omega_* are inertial body rates (the gyros' truth); rate_*
the Earth-relative ones (JSBSim's p, q, r, for the pilot's damping); force_* / mass_kg is
JSBSim's accelerometer truth at the CG (docs/jsbsim.md), kept for checks."""
FIELD = {name: k for k, (name, _, _) in enumerate(FIELDS)}
"""Index of each field in the list ``Fdm.read`` returns."""


def columns(states, *names):
    """Columns of a stack of states (n, len(FIELDS)) by FIELDS name, as an (n, k) array."""
    return states[:, [FIELD[name] for name in names]]


COCKPIT = (
    # (name, JSBSim property): what FlightGear and the keyboard panel show of the model
    ("elevator", "fcs/elevator-pos-norm"),
    ("left_aileron", "fcs/left-aileron-pos-norm"),
    ("right_aileron", "fcs/right-aileron-pos-norm"),
    ("rudder", "fcs/rudder-pos-norm"),
    ("flaps", "fcs/flap-pos-norm"),
    ("elevator_deg", "fcs/elevator-pos-deg"),
    ("aileron_deg", "fcs/left-aileron-pos-deg"),
    ("rudder_deg", "fcs/rudder-pos-deg"),
    ("flaps_deg", "fcs/flap-pos-deg"),
    ("engine_rpm", "propulsion/engine/engine-rpm"),
    ("gear", "gear/gear-pos-norm"),
)
"""Surface positions (normalised, and in degrees: positive elevator trailing edge down, nose
down; positive rudder yaws left), the first engine's throttle position and its speed (rev/min;
0 for a model without one), the gear's position (1 down), read only when shown
(``Fdm.cockpit``)."""
BRAKES = ("fcs/left-brake-cmd-norm", "fcs/right-brake-cmd-norm", "fcs/center-brake-cmd-norm")
THROTTLE = "fcs/throttle-cmd-norm"
MAX_ENGINES = 16
"""Throttles fcs/throttle-cmd-norm[1..] are looked for up to this index."""
CONTROLS = ("fcs/elevator-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm")
FLAPS = "fcs/flap-cmd-norm"
GEAR = "gear/gear-cmd-norm"
REMOVED_ELEMENTS = ("input", "output")
"""Top-level elements of a model file that open sockets or write files: dropped from the copy."""


class FlightModelError(RuntimeError):
    """JSBSim could not load or start the model."""


def root_dir():
    """The folder of JSBSim's data (aircraft/, engine/, systems/): the jsbsim package's own
    folder, where the wheel ships it. jsbsim.get_default_root_dir() looks beside the running
    interpreter's prefix only, and fails when jsbsim is imported from another environment's
    site-packages (a PYTHONPATH or a .pth file)."""
    import jsbsim

    package = Path(jsbsim.__file__).resolve().parent
    return package if (package / "aircraft").is_dir() else Path(jsbsim.get_default_root_dir())


def _write_model_copy(model, root, aircraft_dir):
    """Copy the installed model folder to aircraft_dir/model without REMOVED_ELEMENTS."""
    source = Path(root) / "aircraft" / model
    if not (source / f"{model}.xml").is_file():
        raise FlightModelError(
            f"the jsbsim package has no aircraft model {model!r} (looked in {source})"
        )
    target = Path(aircraft_dir) / model
    shutil.copytree(source, target)
    tree = ET.parse(target / f"{model}.xml")
    top = tree.getroot()
    for element in [e for e in top if e.tag in REMOVED_ELEMENTS]:
        top.remove(element)
    tree.write(target / f"{model}.xml", encoding="utf-8", xml_declaration=True)


class Fdm:
    """A JSBSim aircraft at JSBSIM_RATE_HZ, read and commanded in SI units.

    model: name of a model in the installed wheel ("737", "c172p").
    """

    def __init__(self, model):
        os.environ.setdefault("JSBSIM_DEBUG", "0")  # the constructor reads it: no banner on stdout
        root = root_dir()
        import jsbsim

        self.exec = jsbsim.FGFDMExec(str(root))
        self.exec.set_debug_level(0)
        with tempfile.TemporaryDirectory(prefix="ins_sim_model_") as aircraft_dir:
            _write_model_copy(model, root, aircraft_dir)
            self.exec.set_aircraft_path(aircraft_dir)
            if not self.exec.load_model(model):
                raise FlightModelError(f"JSBSim could not load the model {model!r}")
        self.exec.set_dt(1.0 / JSBSIM_RATE_HZ)
        catalog = {entry.split(" ")[0] for entry in self.exec.get_property_catalog()}
        throttles = [THROTTLE] + [
            f"{THROTTLE}[{k}]" for k in range(1, MAX_ENGINES) if f"{THROTTLE}[{k}]" in catalog
        ]
        wanted = [p for _, p, _ in FIELDS] + list(BRAKES) + list(CONTROLS) + throttles + [FLAPS]
        missing = [p for p in wanted if p not in catalog]
        if missing:
            raise FlightModelError(f"model {model!r} lacks the properties {', '.join(missing)}")
        manager = self.exec.get_property_manager()
        node = manager.get_node
        self._getters = [node(p).get_double_value for _, p, _ in FIELDS]
        self._scales = [s for _, _, s in FIELDS]
        self._brakes = [node(p).set_double_value for p in BRAKES]
        self._elevator, self._aileron, self._rudder = (node(p).set_double_value for p in CONTROLS)
        self._throttles = [node(p).set_double_value for p in throttles]
        self._flaps = node(FLAPS).set_double_value
        self._gear = node(GEAR).set_double_value if GEAR in catalog else None
        self._run = self.exec.run
        self.engines = len(throttles)
        self._cockpit = [
            (name, node(p).get_double_value if p in catalog else (lambda: 0.0))
            for name, p in COCKPIT
        ]

    def start(self, lat_deg, lon_deg, elevation_m, heading_deg, cg_height_m, theta_deg):
        """Place the aircraft at rest on the ground, engines running at idle, brakes on.

        elevation_m: the ground's height above the ellipsoid (JSBSim has no geoid);
        cg_height_m: the CG's settled height above it; heading_deg: aviation true heading.
        The order of the settings is the one docs/jsbsim.md gives.
        """
        ex = self.exec
        ex["ic/terrain-elevation-ft"] = elevation_m / FT_M
        ex["ic/lat-geod-deg"] = lat_deg
        ex["ic/long-gc-deg"] = lon_deg
        ex["ic/h-agl-ft"] = cg_height_m / FT_M
        ex["ic/psi-true-deg"] = heading_deg
        ex["ic/theta-deg"] = theta_deg
        ex["ic/phi-deg"] = 0.0
        for axis in "uvw":
            ex[f"ic/{axis}-fps"] = 0.0
        ex["propulsion/set-running"] = -1
        if not ex.run_ic():
            raise FlightModelError("JSBSim refused the initial conditions")
        self.brakes(1.0)
        self.throttle(0.0)

    def read(self):
        """The state now, as a list in FIELDS order (SI, the manual's axes)."""
        return [g() * s for g, s in zip(self._getters, self._scales)]

    def cockpit(self):
        """{name: value} of COCKPIT now; reading changes nothing in the flight."""
        return {name: get() for name, get in self._cockpit}

    def run(self, steps):
        """Advance ``steps`` JSBSim steps of 1/JSBSIM_RATE_HZ s; False if JSBSim stopped."""
        run = self._run
        for _ in range(steps):
            if not run():
                return False
        return True

    def controls(self, elevator, aileron, rudder):
        """Normalised stick and pedals in [-1, 1]; positive elevator is nose down (JSBSim's
        sign)."""
        self._elevator(elevator)
        self._aileron(aileron)
        self._rudder(rudder)

    def throttle(self, fraction):
        """The same throttle fraction, 0..1, on every engine."""
        for set_throttle in self._throttles:
            set_throttle(fraction)

    def brakes(self, fraction):
        """All wheel brakes, 0 (off) to 1 (full)."""
        for set_brake in self._brakes:
            set_brake(fraction)

    def flaps(self, fraction):
        """Flap command, 0 (up) to 1 (full)."""
        self._flaps(fraction)

    def gear(self, down):
        """Landing gear command; a fixed gear ignores it."""
        if self._gear is not None:
            self._gear(1.0 if down else 0.0)


def version():
    """The jsbsim package's version, for run.json."""
    import jsbsim

    return jsbsim.__version__
