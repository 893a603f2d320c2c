# A Cessna 172P circuit where FlightGear shows ground: Keflavik (BIKF, FlightGear's default
# airport and the scenery its Debian package holds). Take-off from runway 29, climb to about
# 300 m above the runway, a left turn onto the downwind leg, and the downwind leg.
# The threshold of runway 29 and its true heading are FlightGear's own airport data
# (Airports/B/I/K/BIKF.threshold.xml: 63.98504419 N, 22.59238152 W, 270.02 deg); the ground's
# height there is FlightGear's scenery's (fgelev: 46.59 m), so that the aircraft FlightGear
# shows rolls on its runway. FlightGear has no geoid: its heights are above the WGS-84
# ellipsoid, as JSBSim's and ins_sim's are.
name: bikf-circuit
description: "Cessna 172P at Keflavik (FlightGear's scenery): take-off, climb to 300 m, left turn to downwind"
aircraft: c172p
start:                       # Keflavik, threshold of runway 29
  lat_deg: 63.98504419
  lon_deg: -22.59238152
  elevation_m: 46.59         # FlightGear's ground at the threshold, above the WGS-84 ellipsoid
  heading_deg: 270.02        # runway 29's true heading
settle_s: 30
align_s: 180
imu:
  rate_hz: 100
seed: 7
phases:
  - name: take-off run
    kind: takeoff
    throttle: 1.0
    pitch_deg: 6.0
    until_agl_m: 60
    max_s: 120
  - name: climb to 300 m
    kind: climb
    alt_m: 347
    throttle: 1.0
    climb_mps: 4
    max_s: 400
  - name: downwind turn
    kind: heading
    heading_deg: 90
    bank_deg: 12
    max_s: 200
  - name: downwind leg
    kind: level
    duration_s: 30
