# Kinematic Jackal calibrated to real runs (docs/sim_to_real.md).
# Produced by: hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml --model kinematic -o config/kinematic_real.yaml
# Fitted (closed loop, in space: e(s) along the course and path length) to:
#   ../shared/data/real_runs/pp_C (pose-only)
#   ../shared/data/real_runs/fzy_C (pose-only)
# Time base: pose-only runs carry no time: turn gain held at 1 (the yaw rate obeys the command in the steady state), which fixes the speed as the one that bends the path as much as the commanded ω does.
# Fitted values ± 1σ [bounds]:
#   speed_gain = 0.7653 ± 0.0100 1 [0.5, 1.1]: realised / commanded forward speed (1 to 2.2 m/s at the 2 m/s command)
#   delay_s = 0.0285 ± 0.0098 s [0, 0.3]: command to wheels transport delay (the sim default is 0.075 s)
#   turn_time_constant_s = 0.0978 ± 0.0142 s [0, 0.5]: first-order yaw-rate lag (wheel loop and traction)
# Residuals (RMS of e_sim(s) − e_real(s); path length sim/real − 1):
#   pp_C: 0.0073 m; -0.066 %
#   fzy_C: 0.0126 m; -0.040 %
#   pp_C: RMSE 0.0235 vs real 0.0245 m, CCT 52.88 vs real 52.91 s
#   fzy_C: RMSE 0.0178 vs real 0.0195 m, CCT 52.45 vs real 52.47 s
kinematic:
  use_wheel_saturation: false
  delay_s: 0.02846
  speed_time_constant_s: 0.1
  turn_time_constant_s: 0.097836
  speed_gain: 0.765342
  turn_gain: 1.0
  effective_half_track_m: 0.275
  max_linear_vel_mps: 2.0
  max_angular_vel_radps: 4.0
  dt_s: 0.001
calibration:
  command: hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml --model kinematic -o config/kinematic_real.yaml
  bags:
  - ../shared/data/real_runs/pp_C
  - ../shared/data/real_runs/fzy_C
  model: kinematic
  runs:
  - name: pp_C
    kind: pose-only
  - name: fzy_C
    kind: pose-only
  time_base: 'pose-only runs carry no time: turn gain held at 1 (the yaw rate obeys the command in the
    steady state), which fixes the speed as the one that bends the path as much as the commanded ω does'
  fitted:
    speed_gain:
      value: 0.765342
      sigma: 0.009965
      bounds:
      - 0.5
      - 1.1
      unit: '1'
      meaning: realised / commanded forward speed (1 to 2.2 m/s at the 2 m/s command)
    delay_s:
      value: 0.02846
      sigma: 0.009841
      bounds:
      - 0.0
      - 0.3
      unit: s
      meaning: command to wheels transport delay (the sim default is 0.075 s)
    turn_time_constant_s:
      value: 0.097836
      sigma: 0.014249
      bounds:
      - 0.0
      - 0.5
      unit: s
      meaning: first-order yaw-rate lag (wheel loop and traction)
  correlation:
  - - 1.0
    - -0.197
    - -0.27
  - - -0.197
    - 1.0
    - -0.608
  - - -0.27
    - -0.608
    - 1.0
  residuals:
    pp_C:
      profile_rms_m: 0.00726
      path_length_error: -0.00066
    fzy_C:
      profile_rms_m: 0.01265
      path_length_error: -0.0004
  cost: 269.616184
  start_cost: 301.436802
  n_residuals: 2100
  autocorrelation_samples: 27.09
  evaluations: 97
  wall_time_s: 151.9
