# Take-off and a climb to about 3000 m above the runway with a level-off (the manual, section
# 4.1): pitch within 2-8 deg and thrust back to 60 % after the take-off.
name: climb
description: "737: take-off and a climb to about 3000 m with a level-off"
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
seed: 2
phases:
  - name: take-off run
    kind: takeoff
    throttle: 0.95
    pitch_deg: 6.5
    until_agl_m: 100
    max_s: 120
  - name: climb to 3000 m
    kind: climb
    alt_m: 3190
    throttle: 0.6
    climb_mps: 3               # what the 737 sustains at 60 % thrust (aircraft/737.yaml)
    pitch_max_deg: 7.0
    max_s: 1500
  - name: level-off
    kind: level
    duration_s: 90
