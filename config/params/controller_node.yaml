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
    # Conversion of a plan received while standing (qp_controller/gait/conversion.py, docs/graph.md):
    # as_planned (the planner's steps, times and CoM) or robot_paced (its contact path in 0.4 s robot
    # steps, as ltl_walk env1). Must equal sim_node's gait (ltl_launch --gait sets both). A mid-walk
    # replacement is always as planned.
    gait: robot_paced
    # Ticks from the state a command answers to the tick that applies it: must equal sim_node's
    # actuation_delay_ticks (ltl_launch --actuation-delay-ticks sets both); with 1 the controller
    # solves at the state predicted one tick ahead (qp_controller/delay_compensation.py) [ticks].
    actuation_delay_ticks: 0
