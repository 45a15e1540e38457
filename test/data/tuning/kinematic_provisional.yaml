# Provisional kinematic preset for tuning (issue 11), from issue 10's hand check against the
# real course-C runs: RMSE 0.0246 / 0.0175 m, CCT 52.90 / 52.50 s (real 0.0245 / 0.0195,
# 52.91 / 52.47). Replaced by config/kinematic_real.yaml once the sim-to-real fit ships it.
kinematic:
  use_wheel_saturation: false
  delay_s: 0.079
  speed_time_constant_s: 0.10
  turn_time_constant_s: 0.10
  speed_gain: 0.76
  turn_gain: 1.0
  max_linear_vel_mps: 2.0
  max_angular_vel_radps: 4.0
  dt_s: 0.001
