# Take-off and about one hour of cruise with a few turns, for the Schuler-scale studies
# (the Schuler period is 84.4 min): a climb to about 2000 m above the runway, then legs of
# level flight joined by heading changes.
name: cruise-1h
description: "737: take-off, climb to about 2000 m, an hour of cruise with heading changes"
aircraft: "737"
start:                       # Moscow Sheremetyevo, runway 24L (heading rounded)
  lat_deg: 55.9727
  lon_deg: 37.4147
  elevation_m: 190.0         # the runway's height above the WGS-84 ellipsoid
  heading_deg: 246.0         # aviation true heading, clockwise from North
settle_s: 30
align_s: 180
imu:
  rate_hz: 100
  lever_arm_m: [0.0, 0.0, 0.0]
seed: 4
phases:
  - name: take-off run
    kind: takeoff
    throttle: 0.95
    pitch_deg: 6.5
    until_agl_m: 100
    max_s: 120
  - name: climb to 2000 m
    kind: climb
    alt_m: 2190
    throttle: 0.6
    climb_mps: 3               # what the 737 sustains at 60 % thrust (aircraft/737.yaml)
    pitch_max_deg: 7.0
    max_s: 1000
  - name: leg 1
    kind: level
    duration_s: 900
  - name: turn to 336
    kind: heading
    heading_deg: 336
    bank_deg: 10
    max_s: 200
  - name: leg 2
    kind: level
    duration_s: 900
  - name: turn to 156
    kind: heading
    heading_deg: 156
    bank_deg: 12
    max_s: 400
  - name: leg 3
    kind: level
    duration_s: 900
  - name: turn to 246
    kind: heading
    heading_deg: 246
    bank_deg: 10
    max_s: 200
  - name: leg 4
    kind: level
    duration_s: 500
