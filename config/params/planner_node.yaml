# ROS parameter file of planner_node (ltl_planner/planner_node.py).
planner_node:
  ros__parameters:
    # Environment: a name in config/environments (without .yaml) or a path.
    environment: env1
    # Keyframe selection scenario of paper Sec. VI (scn1: the rules of Example 3).
    scenario: scn1
    # A* heuristic (paper Sec. V: automaton level sets).
    heuristic: levelset
    # Wall-clock bound of one planning request [s]; past it the task is answered `failed`.
    timeout_s: 60.0
    # Longer tasks are rejected at once, without reaching the parser [characters].
    max_task_chars: 65536
    # Address-space cap of the planning worker process [MiB]; 0 for none.
    worker_memory_limit_mb: 4096
    # Every n-th CoM sample goes into /plan/com_path [-].
    com_path_stride: 10
    # A plan from a step boundary of the walk (a task received mid-walk) that is ready less than this
    # before that touchdown is not published but re-planned from the newest boundary [s, simulation].
    late_plan_margin_s: 0.02
    # Re-plans of one task whose plans keep coming too late before it fails, naming the fix [-].
    max_late_replans: 3
    # Plan the robot's feet (ltl_planner/environment/footholds.py): every successor's left and right
    # footholds stand inside their level, keep the edge distances, lateral separation and obstacle
    # clearances of the foothold model (docs/planner.md); false: the paper's contact-point check
    # (Table I, `python -m ltl_planner.bench`).
    plan_footholds: true
    # The foothold model's numbers. Defaults: FootholdModel in footholds.py, the one source; a field
    # set in a 'footholds:' section here overrides it (checked at start: file, key, expected range,
    # fix), e.g.
    #   footholds: {level_margin_m: 0.08, obstacle_clearance_m: 0.15}
    # Keys: step_width_m, foot_radius_m, level_margin_m, drop_margin_per_drop, step_down_base_m,
    # step_down_per_drop, lateral_separation_min_m, obstacle_clearance_m, leg_ahead_m, leg_behind_m,
    # leg_clearance_m, step_to_rise_m (0.1: the 0.15 m stairs are walked step-to). controller_node and
    # sim_node convert plans with FootholdModel's defaults, not with this section.
