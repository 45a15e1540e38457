# Dynamic Jackal model (sim_jackal.dynamic.params.JackalParams), the authors' values: PAPER.md §5.
# Body frame: x forward, y left, z up; the chassis box is centred on it. Every field is required.

# Chassis
chassis_mass_kg: 16.523
chassis_box_size_m: [0.420, 0.310, 0.184]        # length, width, height; its 8 corners touch ground
chassis_com_m: [0.012, 0.002, 0.067]
chassis_inertia_kgm2:                           # about the centre of mass
  - [0.3136, -0.0008, 0.0164]
  - [-0.0008, 0.3922, 0.0009]
  - [0.0164, 0.0009, 0.4485]

# Wheels (revolute about body y)
wheel_mass_kg: 0.477
wheel_radius_m: 0.098
wheel_width_m: 0.040
wheel_inertia_kgm2: [0.0013, 0.0024, 0.0013]      # diagonal, about the hub
wheel_hub_positions_m:                          # front_left, front_right, rear_left, rear_right
  - [0.131, 0.187795, -0.0345]
  - [0.131, -0.187795, -0.0345]
  - [-0.131, 0.187795, -0.0345]
  - [-0.131, -0.187795, -0.0345]
rim_points: 32                                  # contact points per rim

# Ground: f_n = sqrt(delta) (K delta - D zdot), Coulomb friction mu (Azad & Featherstone)
ground_stiffness_npm1p5: 1.0e+6                 # N/m^1.5 (PyYAML needs the exponent sign)
ground_damping_nspm1p5: 1000.0
ground_friction_mu: 0.85
gravity_mps2: 9.81

# Wheel speed loop: one PID per wheel on rim surface speed
pid_kp_nm_per_mps: 4.0
pid_ki_nm_per_m: 500.0
pid_kd_nm_per_mps2: -0.002
pid_integral_limit_nm: 7.0                      # |Ki * integral| <= this (= the torque limit)
wheel_speed_limit_mps: 2.2
wheel_torque_limit_nm: 7.0

# Command mapping v_left,right = 0.9782 v -/+ 0.275 omega, and transport delay
cmd_linear_gain: 0.9782
cmd_angular_gain_m: 0.275
delay_s: 0.075

# Integration step (0.5 ms: the PID limit-cycles at 1 ms, see docs/simulator.md)
dt_s: 0.0005
