# env1 -- modelled on Fig. 1 of the paper (the paper gives no coordinates; see docs/planner.md).
# Ground level with an upper level (two stairs up) and a lower level (one stair down), solid
# obstacles, green 'obs' regions to avoid, and red, blue and yellow task regions.
name: env1
description: "Fig. 1-like: ground, upper level up 2 stairs, lower level down 1 stair, obstacles, r/b/y/green regions"
world: {min: [0.0, 0.0], max: [12.0, 10.0]}
propositions: [blue, obs, red, yellow]
start: {position: [1.0, 1.0], heading: 0.0, com_height: 0.65, com_velocity: 0.5}
robot: {clearance_m: 0.1, max_step_rise_m: 0.2, foot_edge_margin_m: 0.05}
keyframe_values:            # Sec. VII-A
  heading_change: [-0.3, 0.0, 0.3]
  step_length: [0.4, 0.5, 0.6]
  apex_velocity: [0.4, 0.5, 0.6]
  apex_height: [0.6, 0.65, 0.7]
  switch_height: [0.63, 0.65, 0.68]
terrain:
  ground: {height: 0.0, action: gd}
  levels:
    - {name: upper, action: ul, height: 0.45, box: {min: [8.0, 6.0], max: [12.0, 10.0]}}
    - {name: lower, action: ll, height: -0.30, box: {min: [0.0, 7.1], max: [4.0, 10.0]}}
  stairs:
    # Up to the upper level: treads at x in [6.8, 7.4] (0.15 m) and [7.4, 8.0] (0.30 m), as wide as the
    # upper level (y in [6, 10]; 2.0 m in Table I's env*_table1.yaml): the robot's feet need 0.08 m from
    # a drop and 0.125-0.2 m from a riser, so a 2 m stair leaves the upper level no room to turn back
    # to it after red (docs/planner.md, 'Worlds for the robot's feet').
    - {name: stairs_up, start: [6.8, 8.0], direction: "+x", count: 2, rise: 0.15, run: 0.6, width: 4.0,
       base_height: 0.0, action: st, approach: 0.6}
    # Down to the lower level: one tread at y in [6.5, 7.1] (-0.15 m), ascending towards -y, as wide as
    # the lower level (x in [0, 4]; 2.0 m in Table I): the U-turn in the lower level (1.33 m radius)
    # ends 2.7 m to the side of where it began, outside a 2 m stair less its edge distances.
    - {name: stairs_down, start: [2.0, 7.1], direction: "-y", count: 1, rise: 0.15, run: 0.6, width: 4.0,
       base_height: -0.30, action: st, approach: 0.6}
regions:
  - {prop: blue, colour: blue, box: {min: [0.8, 8.2], max: [2.6, 9.7]}}
  - {prop: red, colour: red, box: {min: [10.0, 8.0], max: [11.6, 9.6]}}
  - {prop: yellow, colour: gold, box: {min: [10.0, 0.6], max: [11.6, 2.4]}}
  - {prop: obs, colour: green, box: {min: [4.6, 0.0], max: [6.0, 3.0]}}
  - {prop: obs, colour: green, box: {min: [8.2, 3.4], max: [9.6, 5.0]}}
obstacles:
  - {name: pillar, box: {min: [3.0, 3.0], max: [4.0, 5.6]}, height: 1.0}
  # Ends 0.2 m short of the widened stairs_up (y = 6.6 in Table I, where it would stand on tread 1).
  - {name: wall, box: {min: [6.4, 3.6], max: [6.9, 5.8]}, height: 1.0}
  - {name: crate, box: {min: [9.0, 6.5], max: [9.6, 7.3]}, height: 0.6}
