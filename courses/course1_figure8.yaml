# course1_figure8: generated from the authors' reference/courses/course1_figure8.csv (x_m, y_m), values verbatim.
name: course1_figure8
description: >-
  Test Course 1 of the paper (PAPER.md section 6): a figure eight of two 1.5 m radius circles
  meeting at the origin, cut into 30 degree chords; it tests steering disturbance at (below) the
  minimum turn radius and phase lag. Waypoints copied exactly from the authors'
  course1_figure8.csv; the robot starts at the origin facing along the first segment.
speed: 2.0
waypoints:
  - [0.0000, 0.0000]
  - [0.7500, -0.2010]
  - [1.2990, -0.7500]
  - [1.5000, -1.5000]
  - [1.2990, -2.2500]
  - [0.7500, -2.7990]
  - [0.0000, -3.0000]
  - [-0.7500, -2.7990]
  - [-1.2990, -2.2500]
  - [-1.5000, -1.5000]
  - [-1.2990, -0.7500]
  - [-0.7500, -0.2010]
  - [0.0000, 0.0000]
  - [0.7500, 0.2010]
  - [1.2990, 0.7500]
  - [1.5000, 1.5000]
  - [1.2990, 2.2500]
  - [0.7500, 2.7990]
  - [0.0000, 3.0000]
  - [-0.7500, 2.7990]
  - [-1.2990, 2.2500]
  - [-1.5000, 1.5000]
  - [-1.2990, 0.7500]
  - [-0.7500, 0.2010]
  - [0.0000, 0.0000]
