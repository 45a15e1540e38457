# The HRBR fuzzy law of Dekhterman et al. (2024) as data (PAPER.md §3, paper Tables 1-2).
#
# `hrbr-nav fis build config/fuzzy/hrbr_hierarchy.yaml -o config/fuzzy/hrbr_fuzzy.fis` turns it
# into the 40-rule Mamdani system; the result equals the authors' fuzzyControl.fis rule for rule.
# Numbers are the authors' (MATLAB single-precision values printed with 15 digits), kept as
# they are: the "1.6" corner of dist_err_line is 1.60000002384186 and the angle shoulders sit at
# the single-precision pi 3.14159274101257, a little beyond the wrapped range (-pi, pi].
#
# Regions (FRCS): each region names the variables that select it (`when`, one term or a list of
# terms per variable), the variable judged inside it (`judge`) and the output term for every term
# of the judged variable (`then`). One rule per (selecting terms, judged term), in the order
# written here; all rules use AND and weight 1.

system:
  name: fuzzyControlDistNewTunedCorrected
  type: mamdani
  and_method: prod
  or_method: probor
  imp_method: prod
  agg_method: probor
  defuzz_method: centroid
  num_points: 3000          # centroid samples of the authors' Simulink Fuzzy Logic Controller

inputs:
  - signal: dist_err_line   # m, positive right of the segment direction A->B
    name: distance_line
    range: [-100.0, 100.0]
    terms:
      - {name: far left, kind: trapmf, params: [-100.0, -100.0, -2.0, -1.60000002384186]}
      - {name: near_left, kind: trapmf, params: [-2.0, -1.60000002384186, -1.3980758190155, -0.798070013523102]}
      - {name: close left, kind: trapmf, params: [-1.3980758190155, -0.798070013523102, -0.324669063091278, -0.0164487212896347]}
      - {name: zero, kind: trapmf, params: [-0.324669063091278, -0.0164487212896347, 0.0164487212896347, 0.324669063091278]}
      - {name: close right, kind: trapmf, params: [0.0164487212896347, 0.324669063091278, 0.798070013523102, 1.3980758190155]}
      - {name: near_right, kind: trapmf, params: [0.798070013523102, 1.3980758190155, 1.60000002384186, 2.0]}
      - {name: far right, kind: trapmf, params: [1.60000002384186, 2.0, 100.0, 100.0]}
  - signal: theta_far       # rad, bearing of the far point F minus heading
    name: theta_{Far}
    range: [-3.15, 3.15]
    terms:
      - {name: far-left, kind: trapmf, params: [-3.14159274101257, -3.14159274101257, -2.45000004768372, -1.39999997615814]}
      - {name: close-left, kind: trapmf, params: [-2.45000004768372, -1.39999997615814, -1.20000004768372, -0.200000002980232]}
      - {name: zero, kind: trapmf, params: [-1.20000004768372, -0.200000002980232, 0.200000002980232, 1.20000004768372]}
      - {name: close-right, kind: trapmf, params: [0.200000002980232, 1.20000004768372, 1.39999997615814, 2.45000004768372]}
      - {name: far-right, kind: trapmf, params: [1.39999997615814, 2.45000004768372, 3.14159274101257, 3.14159274101257]}
  - signal: theta_near      # rad, segment heading minus heading
    name: theta_{Near}
    range: [-3.15, 3.15]
    terms:
      - {name: far-left, kind: trapmf, params: [-3.14159274101257, -3.14159274101257, -1.45988154411316, -0.855597198009491]}
      - {name: close-left, kind: trapmf, params: [-1.45988154411316, -0.855597198009491, -0.611837863922119, -2.44711864070268e-05]}
      - {name: zero, kind: trapmf, params: [-0.611837863922119, -2.44711864070268e-05, 2.44711864070268e-05, 0.611837863922119]}
      - {name: close-right, kind: trapmf, params: [2.44711864070268e-05, 0.611837863922119, 0.855597198009491, 1.45988154411316]}
      - {name: far-right, kind: trapmf, params: [0.855597198009491, 1.45988154411316, 3.14159274101257, 3.14159274101257]}
  - signal: theta_lookahead # rad, next segment heading minus heading
    name: theta_{Lookahead}
    range: [-3.15, 3.15]
    terms:
      - {name: far-left, kind: trapmf, params: [-3.14159274101257, -3.14159274101257, -2.39091968536377, -1.41350150108337]}
      - {name: close-left, kind: trapmf, params: [-2.39091968536377, -1.41350150108337, -0.940927147865295, -0.00344408606179059]}
      - {name: zero, kind: trapmf, params: [-0.940927147865295, -0.00344408606179059, 0.00344408606179059, 0.940927147865295]}
      - {name: close-right, kind: trapmf, params: [0.00344408606179059, 0.940927147865295, 1.41350150108337, 2.39091968536377]}
      - {name: far-right, kind: trapmf, params: [1.41350150108337, 2.39091968536377, 3.14159274101257, 3.14159274101257]}
  - signal: dist_err_target # m, distance to the target waypoint B
    name: distance_target
    range: [-100.0, 100.0]
    terms:
      - {name: close, kind: trapmf, params: [-100.0, -100.0, 0.0, 0.641805529594421]}
      - {name: far, kind: trapmf, params: [0.0, 0.641805529594421, 100.0, 100.0]}

outputs:
  - signal: angular_vel     # rad/s, positive counter-clockwise; "right" terms are negative
    name: Angular
    range: [-8.0704, 8.0704]
    terms:
      - {name: right4, kind: trimf, params: [-8.07, -7.07, -6.07]}
      - {name: right3, kind: trimf, params: [-7.0561, -6.0561, -5.0561]}
      - {name: right2, kind: trimf, params: [-5.9934, -4.9934, -3.99]}
      - {name: right1, kind: trimf, params: [-4.3981, -3.398, -2.3981]}
      - {name: zero, kind: trimf, params: [-1.0, 0.0, 1.0]}
      - {name: left1, kind: trimf, params: [2.3981, 3.3981, 4.3981]}
      - {name: left2, kind: trimf, params: [3.9934, 4.9934, 5.9934]}
      - {name: left3, kind: trimf, params: [5.0561, 6.0561, 7.0561]}
      - {name: left4, kind: trimf, params: [6.0704, 7.0704, 8.0704]}

regions:
  - name: target far, line far left or far right
    when: {dist_err_target: far, dist_err_line: [far left, far right]}
    judge: theta_far
    then: {far-left: right4, close-left: right1, zero: zero, close-right: left1, far-right: left4}
  - name: target far, line near left
    when: {dist_err_target: far, dist_err_line: near_left}
    judge: theta_near
    then: {far-left: right4, close-left: right3, zero: right2, close-right: right1, far-right: left2}
  - name: target far, line near right
    when: {dist_err_target: far, dist_err_line: near_right}
    judge: theta_near
    then: {far-left: right2, close-left: left1, zero: left2, close-right: left3, far-right: left4}
  - name: target far, line close left
    when: {dist_err_target: far, dist_err_line: close left}
    judge: theta_near
    then: {far-left: right4, close-left: right3, zero: right1, close-right: zero, far-right: left3}
  - name: target far, line close right
    when: {dist_err_target: far, dist_err_line: close right}
    judge: theta_near
    then: {far-left: right3, close-left: zero, zero: left1, close-right: left3, far-right: left4}
  - name: target far, line zero
    when: {dist_err_target: far, dist_err_line: zero}
    judge: theta_near
    then: {far-left: right3, close-left: right1, zero: zero, close-right: left1, far-right: left3}
  - name: target near
    when: {dist_err_target: close}
    judge: theta_lookahead
    then: {far-left: right4, close-left: right2, zero: zero, close-right: left2, far-right: left4}
