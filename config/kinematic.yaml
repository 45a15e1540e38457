# Kinematic Jackal (sim_jackal/kinematic.py): a unicycle behind the command delay with
# first-order lags on v and ω. `hrbr-nav sim calibrate` rewrites these from the dynamic model
# or from a bag of the real robot.
kinematic:
  delay_s: 0.075
  speed_time_constant_s: 0.1
  turn_time_constant_s: 0.1
  speed_gain: 1.0
  turn_gain: 1.0
  max_linear_vel_mps: 2.0
  max_angular_vel_radps: 4.0
  dt_s: 0.001
