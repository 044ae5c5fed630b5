# One stance-foot placement p_k of a footstep plan (paper eq. (1)).
# All positions are in the frame named by the enclosing plan's header.frame_id ("world").

uint8 LEFT = 0
uint8 RIGHT = 1

# Stance foot contact point p_k in world [m].
geometry_msgs/Point position
# Heading psi_k of the step's local frame about world +z [rad], counter-clockwise from world +x.
float64 heading_rad
# Which foot is the stance foot during this step: LEFT or RIGHT.
uint8 foot
# t_k: time at which this step starts, measured from the plan's start [s].
float64 start_time_s
# zeta_k: stance-foot switching time within this step, measured from the plan's start [s].
float64 switch_time_s
# t_{k+1}: time at which this step ends, measured from the plan's start [s].
float64 end_time_s
# Automaton state q(t_k) at the start of the step (index into the task automaton) [-].
uint32 automaton_state
