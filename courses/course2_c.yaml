# course2_c: generated from the authors' reference/courses/course2_c.csv (x_m, y_m), values verbatim.
name: course2_c
description: >-
  Test Course 2 of the paper (PAPER.md section 6): a 16 m x 18 m "C" lap of straights joined by
  1.22 m radius corners, with left and right turns; it tests overshoot. Waypoints copied exactly
  from the authors' course2_c.csv;
  the robot starts at the origin facing along the first segment.
speed: 2.0
waypoints:
  - [0.0000, 0.0000]
  - [14.7800, 0.0000]
  - [15.6427, -0.3573]
  - [16.0000, -1.2200]
  - [16.0000, -4.7800]
  - [15.6427, -5.6427]
  - [14.7800, -6.0000]
  - [1.2200, -6.0000]
  - [0.3573, -6.3573]
  - [0.0000, -7.2200]
  - [0.0000, -10.7800]
  - [0.3573, -11.6427]
  - [1.2200, -12.0000]
  - [14.7800, -12.0000]
  - [15.6427, -12.3573]
  - [16.0000, -13.2200]
  - [16.0000, -16.7800]
  - [15.6427, -17.6427]
  - [14.7800, -18.0000]
  - [-3.7800, -18.0000]
  - [-4.6427, -17.6427]
  - [-5.0000, -16.7800]
  - [-5.0000, -1.2200]
  - [-4.6427, -0.3573]
  - [-3.7800, 0.0000]
  - [0.0000, 0.0000]
