# ROS parameter file of task_monitor (ltl_planner/task_monitor_node.py).
task_monitor:
  ros__parameters:
    environment: env1
    # Read every n-th /sim/com sample (1 kHz) into the automaton [-].
    sample_stride: 10
