"""Tracks for other programs (the ``export`` command, app.export): the truth and a navigated
track of a run, with their heights, rendered as KML 2.2 (Google Earth; written with fastkml) or
GPX 1.1 (any GPS tool; written with gpxpy).

Each track is a separate line (KML: a styled ``gx:Track`` of ``when`` and ``gx:coord``, truth
yellow and navigation red, so that Google Earth's time slider plays the flight; GPX: one track
each), with the start, the lift-off and both ends as points. Google Earth reads KML's
``absolute`` and GPS tools read GPX's ``ele`` as heights above mean sea level, so both files
hold H = h - N, the project's ellipsoidal height h less the EGM96 geoid's N (nav.geoid; about
15 m near Moscow), and say so. Tracks are decimated to one sample every EVERY_S of simulation
time, the first and last samples and the lift-off kept. Both files need dates: simulation time
t is EPOCH + t. Coordinates are rounded to DEG_DECIMALS (1e-7 deg, 1.1 cm of latitude) and
heights to cm.
"""

from datetime import UTC, datetime, timedelta

import numpy as np

from ins_sim.nav import geoid
from ins_sim.report.settings_tables import DEG_DECIMALS

EVERY_S = 1.0
"""Simulation seconds between exported points (a 250 m/s aircraft in a 25 deg turn strays
0.6 m from the chord of one second: the sagitta v^2 dt^2 / (8 R), R = v^2 / (g tan 25 deg))."""
EPOCH = datetime(2000, 1, 1, tzinfo=UTC)
"""The date of simulation time zero in KML and GPX files."""
HEIGHTS = (
    f"heights above the {geoid.MODEL} geoid (mean sea level): the WGS-84 ellipsoidal height "
    f"less the {geoid.MODEL} geoid undulation"
)
ALT_DECIMALS = 2
KML_COLOURS = {"truth": "ff00ffff", "navigation": "ff0000ff"}
"""Line colours, KML's aabbggrr: opaque yellow and red."""
KML_WIDTHS = {"truth": 3.0, "navigation": 2.0}


def keep_rows(t_s, every_s=EVERY_S, keep_t_s=()):
    """Indices of the samples at times ``t_s`` (s, increasing) that are exported: the first, one
    each ``every_s`` after it, the last, and the sample at or after each of ``keep_t_s``."""
    t_s = np.asarray(t_s, dtype=float)
    if len(t_s) == 0:
        return np.zeros(0, dtype=int)
    marks = t_s[0] + every_s * np.arange(int((t_s[-1] - t_s[0]) // every_s) + 1)
    extra = [t for t in keep_t_s if t is not None and t_s[0] <= t <= t_s[-1]]
    index = np.searchsorted(t_s, np.concatenate([marks - 1e-9, extra]))
    return np.unique(np.append(np.minimum(index, len(t_s) - 1), [0, len(t_s) - 1]))


def points(frame, index):
    """[(t_s, lat_deg, lon_deg, height above the geoid m)] of the rows ``index`` of a table
    (its alt_m above the ellipsoid less nav.geoid.undulation_m), rounded."""
    rows = frame.iloc[index]
    lat, lon = rows["lat_deg"].to_numpy(), rows["lon_deg"].to_numpy()
    above_geoid_m = rows["alt_m"].to_numpy() - geoid.undulation_m(lat, lon)
    return list(
        zip(
            rows["t_s"].to_numpy().tolist(),
            np.round(lat, DEG_DECIMALS).tolist(),
            np.round(lon, DEG_DECIMALS).tolist(),
            np.round(above_geoid_m, ALT_DECIMALS).tolist(),
        )
    )


def when(t_s):
    """The date of simulation time ``t_s``: EPOCH + t."""
    return EPOCH + timedelta(seconds=t_s)


def kml_bytes(title, lines, marks):
    """A KML 2.2 document: one styled gx:Track per track (when EPOCH + t, gx:coord with the
    height above the geoid, altitudeMode absolute), a Point per mark."""
    from fastkml import KML, Document, LineStyle, Placemark, Style, StyleUrl
    from fastkml.enums import AltitudeMode
    from fastkml.geometry import Coordinates, Point
    from fastkml.gx import Track
    from fastkml.times import KmlDateTime

    def style_of(label):
        return "truth" if label == "truth" else "navigation"

    styles = [
        Style(id=kind, styles=[LineStyle(color=KML_COLOURS[kind], width=KML_WIDTHS[kind])])
        for kind in KML_COLOURS
    ]
    features = [
        Placemark(
            name=label,
            description=f"{len(pts)} points, one per {EVERY_S:g} s of simulation time "
            f"t = {pts[0][0]:.2f} to {pts[-1][0]:.2f} s, dated {EPOCH:%Y-%m-%d} + t; {HEIGHTS}",
            style_url=StyleUrl(url=f"#{style_of(label)}"),
            kml_geometry=Track(
                altitude_mode=AltitudeMode.absolute,
                whens=[KmlDateTime(when(t_s)) for t_s, *_ in pts],
                coords=[(lon, lat, alt) for _, lat, lon, alt in pts],
            ),
        )
        for label, pts in lines.items()
    ]
    features += [
        Placemark(
            name=name,
            description=f"t = {pt[0]:.2f} s",
            kml_geometry=Point(
                altitude_mode=AltitudeMode.absolute,
                kml_coordinates=Coordinates(coords=[(pt[2], pt[1], pt[3])]),
            ),
        )
        for name, pt in marks
    ]
    document = Document(name=title, description=HEIGHTS, styles=styles, features=features)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n' + KML(features=[document]).to_string()
    ).encode("utf-8")


def gpx_bytes(title, lines, marks):
    """A GPX 1.1 document: one track per line (times EPOCH + t, ele above the geoid), a
    waypoint per mark."""
    import gpxpy.gpx as gpx_model

    document = gpx_model.GPX()
    document.name = title
    document.description = HEIGHTS
    document.creator = "ins_sim"
    for name, (t_s, lat, lon, alt) in marks:
        document.waypoints.append(
            gpx_model.GPXWaypoint(lat, lon, elevation=alt, time=when(t_s), name=name)
        )
    for label, pts in lines.items():
        track = gpx_model.GPXTrack(name=label)
        segment = gpx_model.GPXTrackSegment()
        segment.points = [
            gpx_model.GPXTrackPoint(lat, lon, elevation=alt, time=when(t_s))
            for t_s, lat, lon, alt in pts
        ]
        track.segments.append(segment)
        document.tracks.append(track)
    return document.to_xml(version="1.1").encode("utf-8")
