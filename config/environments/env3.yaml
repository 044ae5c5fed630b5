# env3 -- modelled on Fig. 8 of the paper: five times the area of env1 (30 m x 20 m against
# 12 m x 10 m) with a maze of solid walls; the paper gives no coordinates (see docs/planner.md).
# Three walls make a serpentine of four 7.5 m corridors; blue is on a lower level in corridor 2,
# red on an upper level in corridor 3, yellow at the far end of corridor 4.
name: env3
description: "Fig. 8-like: 30 x 20 m serpentine maze with lower and upper levels, stairs, r/b/y/green regions"
world: {min: [0.0, 0.0], max: [30.0, 20.0]}
propositions: [blue, obs, red, yellow]
start: {position: [1.5, 1.5], heading: 0.0, com_height: 0.65, com_velocity: 0.5}
robot: {clearance_m: 0.1, max_step_rise_m: 0.2, foot_edge_margin_m: 0.05}
keyframe_values:
  heading_change: [-0.3, 0.0, 0.3]
  step_length: [0.4, 0.5, 0.6]
  apex_velocity: [0.4, 0.5, 0.6]
  apex_height: [0.6, 0.65, 0.7]
  switch_height: [0.63, 0.65, 0.68]
terrain:
  ground: {height: 0.0, action: gd}
  levels:
    - {name: lower, action: ll, height: -0.30, box: {min: [8.0, 16.0], max: [14.6, 20.0]}}
    - {name: upper, action: ul, height: 0.45, box: {min: [15.4, 0.0], max: [22.0, 4.4]}}
  stairs:
    - {name: stairs_down, start: [11.0, 16.0], direction: "-y", count: 1, rise: 0.15, run: 0.6, width: 3.0,
       base_height: -0.30, action: st, approach: 0.6}
    - {name: stairs_up, start: [18.5, 5.6], direction: "-y", count: 2, rise: 0.15, run: 0.6, width: 3.0,
       base_height: 0.0, action: st, approach: 0.6}
regions:
  - {prop: blue, colour: blue, box: {min: [9.0, 17.0], max: [11.0, 19.0]}}
  - {prop: red, colour: red, box: {min: [19.5, 1.0], max: [21.5, 3.0]}}
  - {prop: yellow, colour: gold, box: {min: [27.0, 16.5], max: [29.2, 19.2]}}
  - {prop: obs, colour: green, box: {min: [2.5, 8.0], max: [7.4, 9.5]}}
  - {prop: obs, colour: green, polygon: [[23.0, 9.0], [26.0, 8.0], [27.5, 11.0], [24.5, 12.5]]}
  - {prop: obs, colour: green, box: {min: [12.0, 6.0], max: [14.6, 8.0]}}
obstacles:
  - {name: wall_1, box: {min: [7.4, 0.0], max: [8.0, 14.0]}, height: 1.2}
  - {name: wall_2, box: {min: [14.6, 6.0], max: [15.4, 20.0]}, height: 1.2}
  - {name: wall_3, box: {min: [22.0, 0.0], max: [22.6, 14.0]}, height: 1.2}
  - {name: block_1, box: {min: [3.0, 12.0], max: [5.0, 14.5]}, height: 1.0}
  - {name: block_2, box: {min: [17.0, 10.0], max: [19.5, 12.0]}, height: 1.0}
  - {name: block_3, box: {min: [25.0, 3.0], max: [27.0, 5.0]}, height: 1.0}
