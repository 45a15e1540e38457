# Dynamic Jackal calibrated to real runs (docs/sim_to_real.md).
# Produced by: hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml --model dynamic -o config/jackal_real.yaml --max-evaluations 10 --initial config/kinematic_real.yaml
# Fitted (closed loop, in space: e(s) along the course and path length) to:
#   ../shared/data/real_runs/pp_C (pose-only)
#   ../shared/data/real_runs/fzy_C (pose-only)
# Time base: pose-only runs carry no time: only the dynamic model itself (its wheel loop and skid depend on speed) tells speed from turn, weakly (see the correlation of cmd_linear_gain and cmd_angular_gain_m).
# Fitted values ± 1σ [bounds]:
#   cmd_linear_gain = 0.7554 ± 0.0044 1 [0.5, 1.1]: command mapping factor g of v_l,r = g v ∓ c ω (authors: 0.9782)
#   delay_s = 0.0745 ± 0.0025 s [0, 0.3]: command to wheels transport delay (authors: 0.075 s)
#   cmd_angular_gain_m = 0.2468 ± 0.0019 m [0.15, 0.5]: command mapping factor c of v_l,r = g v ∓ c ω: how hard the wheels turn the robot (authors: 0.275 m)
# Odometry (fixed, not fitted): odometry_model = wheel_imu: the pose is the Jackal EKF's, dead-reckoned along the IMU yaw
#   at the encoders' speed, no sideways slip (jackal/jackal jackal_control/config/robot_localization.yaml; docs/sim_to_real.md)
# Residuals (RMS of e_sim(s) − e_real(s); path length sim/real − 1):
#   pp_C: 0.0066 m; -0.065 %
#   fzy_C: 0.0111 m; -0.028 %
#   pp_C: RMSE 0.0241 vs real 0.0245 m, CCT 52.88 vs real 52.91 s
#   fzy_C: RMSE 0.0144 vs real 0.0195 m, CCT 52.46 vs real 52.47 s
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
cmd_linear_gain: 0.755358
cmd_angular_gain_m: 0.24681
delay_s: 0.074487
dt_s: 0.0005
cmd_max_linear_accel_mps2: 0.0
cmd_max_angular_accel_radps2: 0.0
odometry_model: wheel_imu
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
      value: 0.755358
      sigma: 0.004387
      bounds:
      - 0.5
      - 1.1
      unit: '1'
      meaning: 'command mapping factor g of v_l,r = g v ∓ c ω (authors: 0.9782)'
    delay_s:
      value: 0.074487
      sigma: 0.002495
      bounds:
      - 0.0
      - 0.3
      unit: s
      meaning: 'command to wheels transport delay (authors: 0.075 s)'
    cmd_angular_gain_m:
      value: 0.24681
      sigma: 0.001929
      bounds:
      - 0.15
      - 0.5
      unit: m
      meaning: 'command mapping factor c of v_l,r = g v ∓ c ω: how hard the wheels turn the robot (authors:
        0.275 m)'
  correlation:
  - - 1.0
    - -0.428
    - 0.532
  - - -0.428
    - 1.0
    - -0.712
  - - 0.532
    - -0.712
    - 1.0
  residuals:
    pp_C:
      profile_rms_m: 0.00661
      path_length_error: -0.00065
    fzy_C:
      profile_rms_m: 0.01108
      path_length_error: -0.00028
  cost: 209.82055
  start_cost: 359.067106
  n_residuals: 2100
  autocorrelation_samples: 8.95
  evaluations: 27
  wall_time_s: 189.5
