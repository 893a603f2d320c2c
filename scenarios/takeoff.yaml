# The manual's take-off (section 4.1): three minutes of alignment with the brakes on, thrust
# 95 %, nose-up elevator, brakes off, lift-off with the pitch held within 2-8 deg, thrust back
# to 40-60 % with the vertical speed controlled, a climb to about 1000 m and a level-off.
name: takeoff
description: "737: the manual's take-off (section 4.1), a climb to about 1000 m and a level-off"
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
seed: 1
sensor_errors:               # fly also writes imu-tactical.txt: the same flight seen by a tactical IMU
  tactical:
    preset: tactical
phases:
  - name: take-off run
    kind: takeoff
    throttle: 0.95
    pitch_deg: 6.5
    until_agl_m: 100
    max_s: 120
  - name: climb to 1000 m
    kind: climb
    alt_m: 1190
    throttle: 0.6
    climb_mps: 3               # what the 737 sustains at 60 % thrust (aircraft/737.yaml)
    pitch_max_deg: 7.0
    max_s: 400
  - name: level-off
    kind: level
    duration_s: 60
