# test_enclosed -- the only red region is walled in by solid obstacles (tests/ltl_locomotion/test_faults_*.py):
# `F red` names a proposition that exists but can be reached only through an obstacle, so the planner
# must answer `infeasible`, quickly, with its reason.
name: test_enclosed
description: "test_small's flat 4.5 m x 3 m world with red walled in by a closed ring of obstacles"
world: {min: [0.0, 0.0], max: [4.5, 3.0]}
propositions: [obs, red, yellow]
start: {position: [0.5, 1.5], heading: 0.0, com_height: 0.65, com_velocity: 0.5}
robot: {clearance_m: 0.1, max_step_rise_m: 0.2, foot_edge_margin_m: 0.05}
keyframe_values:
  heading_change: [-0.3, 0.0, 0.3]
  step_length: [0.4, 0.5, 0.6]
  apex_velocity: [0.4, 0.5, 0.6]
  apex_height: [0.6, 0.65, 0.7]
  switch_height: [0.63, 0.65, 0.68]
terrain:
  ground: {height: 0.0, action: gd}
  # As in test_small: present only because the keyframe rules name every action (gd, st, ul, ll).
  levels:
    - {name: upper, action: ul, height: 0.30, box: {min: [3.9, 0.0], max: [4.5, 0.6]}}
    - {name: lower, action: ll, height: -0.15, box: {min: [0.0, 0.0], max: [0.6, 0.4]}}
  stairs:
    - {name: step_up, start: [3.3, 0.3], direction: "+x", count: 1, rise: 0.15, run: 0.6, width: 0.6,
       base_height: 0.0, action: st, approach: 0.3}
regions:
  # Red sits beside the straight path inside a ring of walls; yellow is open ahead (the control case).
  - {prop: red, colour: red, box: {min: [1.8, 0.3], max: [2.4, 0.7]}}
  - {prop: yellow, colour: gold, box: {min: [2.9, 0.9], max: [3.9, 2.1]}}
  - {prop: obs, colour: green, box: {min: [0.0, 2.6], max: [4.5, 3.0]}}
obstacles:
  # A closed ring of walls 0.1 m thick around red: no foothold or CoM sample gets inside.
  - {name: wall_west, box: {min: [1.6, 0.1], max: [1.7, 0.9]}, height: 1.0}
  - {name: wall_east, box: {min: [2.5, 0.1], max: [2.6, 0.9]}, height: 1.0}
  - {name: wall_south, box: {min: [1.6, 0.1], max: [2.6, 0.2]}, height: 1.0}
  - {name: wall_north, box: {min: [1.6, 0.8], max: [2.6, 0.9]}, height: 1.0}
