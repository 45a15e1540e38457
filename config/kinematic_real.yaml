# Kinematic Jackal calibrated to real runs (docs/sim_to_real.md).
# Produced by: hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml --model kinematic -o config/kinematic_real.yaml
# Fitted (closed loop, in space: e(s) along the course and path length) to:
#   ../shared/data/real_runs/pp_C (pose-only)
#   ../shared/data/real_runs/fzy_C (pose-only)
# Time base: pose-only runs carry no time: turn gain held at 1 (the yaw rate obeys the command in the steady state), which fixes the speed as the one that bends the path as much as the commanded ω does.
# Fitted values ± 1σ [bounds]:
#   speed_gain = 0.7647 ± 0.0133 1 [0.5, 1.1]: realised / commanded forward speed (1 to 2.2 m/s at the 2 m/s command)
#   delay_s = 0.0500 ± 0.0179 s [0, 0.3]: command to wheels transport delay (the sim default is 0.075 s)
#   turn_time_constant_s = 0.0767 ± 0.0278 s [0, 0.5]: first-order yaw-rate lag (wheel loop and traction)
# Residuals (RMS of e_sim(s) − e_real(s); path length sim/real − 1):
#   pp_C: 0.0074 m; -0.072 %
#   fzy_C: 0.0128 m; -0.045 %
#   pp_C: RMSE 0.0232 vs real 0.0245 m, CCT 52.88 vs real 52.91 s
#   fzy_C: RMSE 0.0177 vs real 0.0195 m, CCT 52.45 vs real 52.47 s
kinematic:
  use_wheel_saturation: false
  delay_s: 0.05002
  speed_time_constant_s: 0.1
  turn_time_constant_s: 0.076667
  speed_gain: 0.764653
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
      value: 0.764653
      sigma: 0.013258
      bounds:
      - 0.5
      - 1.1
      unit: '1'
      meaning: realised / commanded forward speed (1 to 2.2 m/s at the 2 m/s command)
    delay_s:
      value: 0.05002
      sigma: 0.017943
      bounds:
      - 0.0
      - 0.3
      unit: s
      meaning: command to wheels transport delay (the sim default is 0.075 s)
    turn_time_constant_s:
      value: 0.076667
      sigma: 0.027848
      bounds:
      - 0.0
      - 0.5
      unit: s
      meaning: first-order yaw-rate lag (wheel loop and traction)
  correlation:
  - - 1.0
    - 0.5
    - -0.539
  - - 0.5
    - 1.0
    - -0.992
  - - -0.539
    - -0.992
    - 1.0
  residuals:
    pp_C:
      profile_rms_m: 0.00742
      path_length_error: -0.00072
    fzy_C:
      profile_rms_m: 0.01279
      path_length_error: -0.00045
  cost: 276.839661
  start_cost: 282.009121
  n_residuals: 2100
  autocorrelation_samples: 30.95
  evaluations: 98
  wall_time_s: 117.6
