# Lockstep and ground-truth health of the simulator node.

# stamp: simulation time of the last completed tick; frame_id: "world".
std_msgs/Header header
# Number of 1 ms simulation ticks completed [-].
uint64 tick
# Ticks on which the controller's command did not arrive within the lockstep timeout and the
# last safe command was held instead [-].
uint64 missed_commands
# Simulated time divided by wall-clock time over the last report period [-].
float64 real_time_factor
# True once the robot has fallen (base height or orientation out of bounds, or a non-foot contact).
bool fell
# Why the robot is considered fallen, or empty.
string detail
