# Kinematic Jackal (sim_jackal/kinematic.py): a unicycle behind the command delay, the
# dynamic model's wheel mapping with its 2.2 m/s rim clamp (use_wheel_saturation), and
# first-order lags on v and ω. `hrbr-nav sim calibrate` rewrites these from the dynamic model
# or from a bag of the real robot.
#
# Fitted by `hrbr-nav sim calibrate` against the dynamic model, protocol 'full' (43 s at 50 Hz)
# (2150 samples; docs/simulator.md, "Calibration of the kinematic model").
# RMS residual: v 0.0742 m/s, ω 0.3004 rad/s; with the uncalibrated defaults: v 0.0766 m/s, ω 0.3466 rad/s.
# The pure unicycle of the first version (use_wheel_saturation: false, turn_gain fitted)
# reached only v 0.1418 m/s, ω 0.4643 rad/s on the same data (defaults: v 0.1887, ω 0.5035).
kinematic:
  use_wheel_saturation: true
  delay_s: 0.0772
  speed_time_constant_s: 0.1154
  turn_time_constant_s: 0.1029
  speed_gain: 1.0038
  turn_gain: 1.0000
  effective_half_track_m: 0.2508
  max_linear_vel_mps: 2.0
  max_angular_vel_radps: 4.0
  dt_s: 0.001
