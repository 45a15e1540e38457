# Kinematic Jackal (sim_jackal/kinematic.py): a unicycle behind the command delay with
# first-order lags on v and ω. `hrbr-nav sim calibrate` rewrites these from the dynamic model
# or from a bag of the real robot.
#
# Fitted by `hrbr-nav sim calibrate` against the dynamic model, protocol 'full' (43 s at 50 Hz)
# (2150 samples; docs/simulator.md, "Calibration of the kinematic model").
# RMS residual: v 0.1418 m/s, ω 0.4643 rad/s; with the uncalibrated defaults: v 0.1887 m/s, ω 0.5035 rad/s.
kinematic:
  use_wheel_saturation: false
  delay_s: 0.0762
  speed_time_constant_s: 0.1063
  turn_time_constant_s: 0.1072
  speed_gain: 0.9129
  turn_gain: 0.9121
  max_linear_vel_mps: 2.0
  max_angular_vel_radps: 4.0
  dt_s: 0.001
