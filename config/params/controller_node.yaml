# ROS parameter file of controller_node (qp_controller/controller_node.py).
controller_node:
  ros__parameters:
    # Ticks between /controller/diagnostics messages (1: every tick) [-].
    diagnostics_stride: 1
    # Environment of the run (terrain heights for the footholds): a name or a path.
    environment: env1
