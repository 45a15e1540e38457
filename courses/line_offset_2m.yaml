# Paper Fig. 4: "a 5 m target path with a 2 m initial offset" (side and heading are not given).
name: line_offset_2m
description: >-
  Tuning course of paper Fig. 4 (the fuzzy far-point factor k sweep): a 5 m straight from (0, 0)
  to (5, 0) with the robot starting 2 m off the line. The paper does not say on which side or
  with which heading; chosen here: the robot starts at (0, 2), i.e. 2 m to the LEFT of the
  direction of travel (dist_err_line = -2.0 m at the start), heading along the line (yaw 0 deg,
  parallel to it).
speed: 2.0
waypoints:
  - [0.0, 0.0]
  - [5.0, 0.0]
start: {x: 0.0, y: 2.0, yaw_deg: 0.0}
