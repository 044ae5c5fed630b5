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
    # Plan with the environment's robot.clearance_m raised to at least this [m]: the biped's shanks
    # and feet need ~0.2 m from obstacles around the planner's centre line (docs/graph.md); 0 keeps
    # the environment file's value (Table I, `python -m ltl_planner.bench`, uses the file's 0.1 m).
    body_clearance_m: 0.2
