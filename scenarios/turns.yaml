# Take-off, then coordinated turns with 5-15 deg of bank (the manual, section 4.1): a 360 deg
# turn each way, a heading change and an S-turn, at about 600 m above the runway.
name: turns
description: "737: take-off, 360 deg turns each way, a heading change and an S-turn at 5-15 deg of bank"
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
seed: 3
phases:
  - name: take-off run
    kind: takeoff
    throttle: 0.95
    pitch_deg: 6.5
    until_agl_m: 100
    max_s: 120
  - name: climb to 600 m
    kind: climb
    alt_m: 790
    throttle: 0.6
    climb_mps: 3               # what the 737 sustains at 60 % thrust (aircraft/737.yaml)
    pitch_max_deg: 7.0
    max_s: 400
  - name: level-off
    kind: level
    duration_s: 30
  - name: 360 to the right
    kind: turn
    turn_deg: 360
    bank_deg: 12
    max_s: 500
  - name: 360 to the left
    kind: turn
    turn_deg: -360
    bank_deg: 12
    max_s: 500
  - name: heading 336
    kind: heading
    heading_deg: 336
    bank_deg: 10
    max_s: 200
  - name: S-turn right
    kind: turn
    turn_deg: 45
    bank_deg: 10
    max_s: 150
  - name: S-turn left
    kind: turn
    turn_deg: -45
    bank_deg: 10
    max_s: 150
  - name: straight
    kind: level
    duration_s: 30
