# ROS parameter file of sim_node (sim_bridge/sim_node.py).
sim_node:
  ros__parameters:
    environment: env1
    gui: false
    # Pace simulated time to the wall clock (ltl_launch --real-time; on with --gui); false runs the
    # lockstep as fast as the machine allows.
    real_time: false
    # Wall-clock wait for the command of a tick before the last command is held [s]. Long on
    # purpose: a controller descheduled on a busy machine must delay the lockstep, not change the
    # walk (at 0.05 s, env1 walks under load held 96-285 ticks on stale torques).
    command_timeout_s: 1.0
    # Wall-clock wait for the controller's first command before the run is abandoned [s].
    startup_timeout_s: 120.0
    # Consecutive held ticks after which the controller is declared dead and sim_node exits [-].
    max_consecutive_missed_commands: 10
    # Ticks between /sim/diagnostics reports [-].
    diagnostics_period_ticks: 100
    # Ticks between two publications of /joint_states, /sim/odom, /sim/com and /sim/contacts/* (10:
    # 100 Hz of simulated time, what a user records); /sim/state carries the same every tick [-].
    state_topics_period_ticks: 10
    # Ticks between two /clock messages (10: simulation time in 10 ms steps for nodes on
    # use_sim_time, which then wake 100 times per simulated second instead of 1000) [-].
    clock_period_ticks: 10
    # Conversion of a plan received while standing (qp_controller/gait/conversion.py, docs/graph.md):
    # as_planned (the planner's steps, times and CoM) or robot_paced (its contact path in 0.4 s robot
    # steps, as ltl_walk env1). Must equal controller_node's gait (ltl_launch --gait sets both). A
    # mid-walk replacement is always as planned.
    gait: robot_paced
    # Ticks from the state a command answers to the tick that applies it (ltl_locomotion/lockstep.py):
    # 0 applies each command on the tick it answers (the two processes take turns); 1, as on a real
    # robot's bus, lets the physics step of tick k run while the controller computes tick k's
    # command, but the controller is tuned without a delay: with 1, stairs4 falls and env1's legs
    # come closer to the terrain (docs/graph.md). ltl_walk --actuation-delay-ticks is the same [ticks].
    actuation_delay_ticks: 0
    # Stop stepping after this many ticks (a bound on simulated time, 1 ms each); 0: no bound [-].
    max_ticks: 0
