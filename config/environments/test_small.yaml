# test_small -- a short flat world for the node-graph tests (tests/ltl_locomotion/test_graph_*.py):
# a few steps from the start to a red region, then a yellow one; a green obs strip off the path.
name: test_small
description: "flat 4 m x 3 m world: red then yellow a few steps ahead, obs strip to the side"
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
  # Out of the way in the far corners: present only because the keyframe rules of scn1/scn2 name
  # every environment action (gd, st, ul, ll).
  levels:
    - {name: upper, action: ul, height: 0.30, box: {min: [3.9, 0.0], max: [4.5, 0.6]}}
    - {name: lower, action: ll, height: -0.15, box: {min: [0.0, 0.0], max: [0.6, 0.4]}}
  stairs:
    - {name: step_up, start: [3.3, 0.3], direction: "+x", count: 1, rise: 0.15, run: 0.6, width: 0.6,
       base_height: 0.0, action: st, approach: 0.3}
regions:
  - {prop: red, colour: red, box: {min: [1.4, 0.9], max: [2.2, 2.1]}}
  - {prop: yellow, colour: gold, box: {min: [2.9, 0.9], max: [3.9, 2.1]}}
  - {prop: obs, colour: green, box: {min: [0.0, 2.6], max: [4.5, 3.0]}}
