# Parameters for a ROS 2 Jazzy Clearpath Jackal (J100): odometry on platform/odom/filtered and a
# TwistStamped cmd_vel, both inside the robot's namespace. Give the namespace on the command line:
#
#   ros2 run hrbr_fuzzy_nav hrbr_controller --ros-args -r __ns:=/j100_0000 \
#       --params-file $(ros2 pkg prefix hrbr_fuzzy_nav)/share/hrbr_fuzzy_nav/config/jackal_jazzy.yaml
#
# `/**/<node>:` applies the values to that node in whatever namespace it runs.
#
# Field defaults (README "On a real Jackal"): the course is placed at wherever the robot stands
# when it starts (course_frame: start_pose), nothing moves until `ros2 service call
# /j100_0000/hrbr_controller/start std_srvs/srv/Trigger`, the run aborts 1 m off the course or
# 90 degrees off its heading, and the speed ramps up over the first 0.5 m.
/**/hrbr_controller:
  ros__parameters:
    law: hrbr_fuzzy                 # or pure_pursuit
    course: course2_c               # a shipped course name or a course YAML path
    linear_velocity: 2.0            # m/s, at most 2.0 (the Jackal's limit); 0 = the course's speed
    max_angular_velocity: 4.0       # rad/s (the Jackal's limit)
    lookahead_distance: 0.5         # m, pure pursuit
    far_point_k: 0.95
    control_rate: 0.0               # 0 = one command per odometry message (50 Hz on a Jackal)
    odom_timeout: 0.5               # s
    odom_topic: platform/odom/filtered
    cmd_topic: cmd_vel
    cmd_vel_stamped: true
    odom_frame_id: odom
    base_frame_id: base_link
    autostart: false                # wait for ~/start (std_srvs/Trigger); ~/stop stops
    course_frame: start_pose        # the course starts where the robot stands at ~/start
    max_cross_track_error: 1.0      # m, |dist_err_line| beyond this aborts the run; 0 = off
    max_heading_error: 1.57         # rad, |theta_near| beyond this aborts the run; 0 = off
    speed_ramp_distance: 0.5        # m, v and ω ramp up from rest over this distance; 0 = off
    speed_ramp_time: 0.0            # s, or over this time (give one of the two)
    dry_run: false                  # true: commands on ~/cmd_vel_dry only (wheels stay still)
/**/hrbr_evaluator:
  ros__parameters:
    course: course2_c
    law: hrbr_fuzzy
    linear_velocity: 2.0
    odom_topic: platform/odom/filtered
    cmd_topic: cmd_vel
    cmd_vel_stamped: true
    status_topic: hrbr_controller/status
    course_topic: hrbr_controller/course
    course_frame: start_pose        # score against the placement the controller recorded
    plot: true
