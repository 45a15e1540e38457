# Paper Fig. 7: "a 3 m stepped course with the step at 1 m" (height 0.5 m and side +y chosen here).
name: step_3m
description: >-
  Tuning course of paper Fig. 7 (pure pursuit control actions for several lookahead distances): a
  3 m straight along +x with a 0.5 m lateral step at x = 1 m, waypoints (0, 0), (1, 0), (1, 0.5),
  (3, 0.5); the step goes to the left (+y), as a 90 degree jog, since the paper gives neither the
  step side nor its height. The robot starts at the origin on the line, facing along it.
speed: 2.0
waypoints:
  - [0.0, 0.0]
  - [1.0, 0.0]
  - [1.0, 0.5]
  - [3.0, 0.5]
