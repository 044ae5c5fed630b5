# ROS parameter file of task_monitor (ltl_planner/task_monitor_node.py).
task_monitor:
  ros__parameters:
    environment: env1
    # Read every n-th /sim/com sample into the automaton (sim_node publishes /sim/com every
    # state_topics_period_ticks, 10 ms of simulated time by default: 1 reads a sample every 10 ms) [-].
    sample_stride: 1
