# One sample c(t) of the planned centre-of-mass trajectory (paper eqs. (13)-(14)).
# Vectors are expressed in the frame named by the enclosing trajectory's header.frame_id ("world").

# t: time since the plan's start [s].
float64 time_s
# CoM position in world [m].
geometry_msgs/Point position
# CoM linear velocity in world [m/s].
geometry_msgs/Vector3 velocity
# CoM linear acceleration in world [m/s^2].
geometry_msgs/Vector3 acceleration
# Index k of the step this sample belongs to [-].
uint32 step_index
# Automaton state q(t) after reading the labels at this sample [-].
uint32 automaton_state
