# An example of the `corners:` course format (README "Courses"): the waypoints are generated.
name: corners_example
description: >-
  Example of a course given by corner points instead of waypoints, the way the authors built
  theirs: straights between the corners [x, y, radius], each interior corner rounded by a
  circular arc of that radius tangent to both straights (the arc does not pass through the
  corner point; it leaves the first straight r tan(turn / 2) before it), the arc cut into the
  fewest equal chords no longer than chord_step. A left turn of radius 1.0 m, a left turn of
  1.5 m, a right turn of 1.0 m, then a 4 m straight.
speed: 2.0
corners:                 # [x, y, radius] in metres; the first and last corners take radius 0
  - [0.0, 0.0, 0.0]
  - [8.0, 0.0, 1.0]
  - [8.0, 6.0, 1.5]
  - [2.0, 6.0, 1.0]
  - [2.0, 10.0, 0.0]
chord_step: 0.5          # longest chord of an arc [m]; the straights stay one segment each
