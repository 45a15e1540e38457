# Dynamic Jackal calibrated to real runs (docs/sim_to_real.md).
# Produced by: hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml --model dynamic -o config/jackal_real.yaml --max-evaluations 10 --initial config/kinematic_real.yaml
# Fitted (closed loop, in space: e(s) along the course and path length) to:
#   ../shared/data/real_runs/pp_C (pose-only)
#   ../shared/data/real_runs/fzy_C (pose-only)
# Time base: pose-only runs carry no time: only the dynamic model itself (its wheel loop and skid depend on speed) tells speed from turn, weakly (see the correlation of cmd_linear_gain and cmd_angular_gain_m).
# Fitted values ± 1σ [bounds]:
#   cmd_linear_gain = 0.7208 ± 0.0090 1 [0.5, 1.1]: command mapping factor g of v_l,r = g v ∓ c ω (authors: 0.9782)
#   delay_s = 0.0421 ± 0.0056 s [0, 0.3]: command to wheels transport delay (authors: 0.075 s)
#   cmd_angular_gain_m = 0.3333 ± 0.0045 m [0.15, 0.5]: command mapping factor c of v_l,r = g v ∓ c ω: how hard the wheels turn the robot (authors: 0.275 m)
# Residuals (RMS of e_sim(s) − e_real(s); path length sim/real − 1):
#   pp_C: 0.0082 m; -0.142 %
#   fzy_C: 0.0119 m; +0.013 %
#   pp_C: RMSE 0.0202 vs real 0.0245 m, CCT 52.84 vs real 52.91 s
#   fzy_C: RMSE 0.0145 vs real 0.0195 m, CCT 52.48 vs real 52.47 s
chassis_mass_kg: 16.523
chassis_box_size_m:
- 0.42
- 0.31
- 0.184
chassis_com_m:
- 0.012
- 0.002
- 0.067
chassis_inertia_kgm2:
- - 0.3136
  - -0.0008
  - 0.0164
- - -0.0008
  - 0.3922
  - 0.0009
- - 0.0164
  - 0.0009
  - 0.4485
wheel_mass_kg: 0.477
wheel_radius_m: 0.098
wheel_width_m: 0.04
wheel_inertia_kgm2:
- 0.0013
- 0.0024
- 0.0013
wheel_hub_positions_m:
- - 0.131
  - 0.187795
  - -0.0345
- - 0.131
  - -0.187795
  - -0.0345
- - -0.131
  - 0.187795
  - -0.0345
- - -0.131
  - -0.187795
  - -0.0345
rim_points: 32
ground_stiffness_npm1p5: 1000000.0
ground_damping_nspm1p5: 1000.0
ground_friction_mu: 0.85
gravity_mps2: 9.81
pid_kp_nm_per_mps: 4.0
pid_ki_nm_per_m: 500.0
pid_kd_nm_per_mps2: -0.002
pid_integral_limit_nm: 7.0
wheel_speed_limit_mps: 2.2
wheel_torque_limit_nm: 7.0
cmd_linear_gain: 0.720785
cmd_angular_gain_m: 0.333346
delay_s: 0.042147
dt_s: 0.0005
calibration:
  command: hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml --model dynamic -o config/jackal_real.yaml
    --max-evaluations 10 --initial config/kinematic_real.yaml
  bags:
  - ../shared/data/real_runs/pp_C
  - ../shared/data/real_runs/fzy_C
  model: dynamic
  runs:
  - name: pp_C
    kind: pose-only
  - name: fzy_C
    kind: pose-only
  time_base: 'pose-only runs carry no time: only the dynamic model itself (its wheel loop and skid depend
    on speed) tells speed from turn, weakly (see the correlation of cmd_linear_gain and cmd_angular_gain_m)'
  fitted:
    cmd_linear_gain:
      value: 0.720785
      sigma: 0.00896
      bounds:
      - 0.5
      - 1.1
      unit: '1'
      meaning: 'command mapping factor g of v_l,r = g v ∓ c ω (authors: 0.9782)'
    delay_s:
      value: 0.042147
      sigma: 0.005627
      bounds:
      - 0.0
      - 0.3
      unit: s
      meaning: 'command to wheels transport delay (authors: 0.075 s)'
    cmd_angular_gain_m:
      value: 0.333346
      sigma: 0.004488
      bounds:
      - 0.15
      - 0.5
      unit: m
      meaning: 'command mapping factor c of v_l,r = g v ∓ c ω: how hard the wheels turn the robot (authors:
        0.275 m)'
  correlation:
  - - 1.0
    - 0.032
    - 0.842
  - - 0.032
    - 1.0
    - -0.162
  - - 0.842
    - -0.162
    - 1.0
  residuals:
    pp_C:
      profile_rms_m: 0.00822
      path_length_error: -0.00142
    fzy_C:
      profile_rms_m: 0.01186
      path_length_error: 0.00013
  cost: 263.333231
  start_cost: 1440.666049
  n_residuals: 2100
  autocorrelation_samples: 9.8
  evaluations: 31
  wall_time_s: 604.4
