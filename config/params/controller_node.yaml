# ROS parameter file of controller_node (qp_controller/controller_node.py).
controller_node:
  ros__parameters:
    # Ticks between /controller/diagnostics messages (1: every tick) [-].
    diagnostics_stride: 1
    # Environment of the run (terrain heights for the footholds): a name or a path.
    environment: env1
    # A task that arrives mid-walk is planned from the first touchdown at least this far ahead
    # (published on /controller/step_boundary; docs/preemption.md) [s of simulation time].
    replan_lead_s: 0.15
