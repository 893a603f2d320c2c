# The Boeing 737 of the jsbsim wheel, as the scenarios fly it (the default aircraft).
# Numbers measured on jsbsim 1.3.3 (docs/jsbsim.md) or tuned on its flights.
model: "737"                 # model folder in jsbsim.get_default_root_dir()/aircraft
flightgear_aircraft: "737-300"  # shown by fgfs; get it with FlightGear's aircraft manager (Debian: c172p, ufo)
cg_height_m: 1.125           # CG above the ground at rest, brakes on (3.69 ft)
settled_pitch_deg: 0.45      # pitch at rest on the gear
rotate_speed_mps: 74.6       # 145 kt: the manual's 70-90 m/s at lift-off
rotation_elevator: -0.5      # fixed nose-up elevator of the rotation (negative: nose up)
takeoff_flaps: 0.375         # flaps 5
flaps_up_agl_m: 300          # flaps up above about 1000 ft
gear_up_agl_m: 10.7          # gear up above 35 ft, wheels off the ground
min_speed_mps: 65            # below this in the air the flight has left the envelope
cruise_speed_mps: 120        # speed the pilot holds after the climb (about 230 kt)
cruise_throttle_min: 0.4     # the manual's thrust after the climb: 40-60 %
cruise_throttle_max: 0.6
level_throttle: 0.53         # neither climbs nor sinks at this thrust, at its climb speed near the ground
climb_mps_per_throttle: 50  # vertical speed per unit of throttle above it (docs/jsbsim.md)
stall_alpha_deg: 14          # angle of attack taken as a stall
pitch_limit_deg: 15          # the manual's pitch limit; beyond it the run fails
bank_limit_deg: 30           # twice the manual's steepest bank
ceiling_m: 11000
lever_arm_m: [0.0, 0.0, 0.0]  # IMU offset from the CG: right wing, nose, up
gains:                       # pilot.py; elevator and aileron commands are normalised to [-1, 1]
  elevator_per_rad: 3.0            # per rad of pitch error (nose-up elevator is negative)
  elevator_per_radps: 1.5          # per rad/s of pitch rate
  elevator_integral_per_rad: 2.0   # per rad s of integrated pitch error
  aileron_per_rad: 2.0             # per rad of bank error
  aileron_per_radps: 1.0           # per rad/s of roll rate
  rudder_per_rad: 0.0              # per rad of sideslip in the air (the yaw damper does it)
  steer_per_rad: -3.0              # rudder per rad of heading error on the ground roll
  pitch_per_mps: 0.01              # rad of pitch per m/s of vertical-speed error
  pitch_integral_per_m: 0.003      # rad of pitch per m of integrated vertical-speed error
  vertical_speed_per_m: 0.08       # m/s of commanded vertical speed per m of height error
  bank_per_rad: 1.5                # rad of bank per rad of heading error
  throttle_per_mps: 0.05           # throttle per m/s of airspeed error
  throttle_integral_per_m: 0.005   # throttle per m of integrated airspeed error
