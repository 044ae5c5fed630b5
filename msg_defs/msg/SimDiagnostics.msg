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
# Closest distance between a leg link (thigh or shank) and the terrain (levels, stairs, obstacles)
# since the previous report, from pybullet.getClosestPoints; negative when penetrating; NaN when no
# leg came within 0.1 m. Queried at an adaptive stride (sim_bridge/leg_clearance.py) [m].
float64 min_leg_terrain_distance_m
# The link of that closest pair, or empty.
string closest_leg_link
# Simulation time of that closest pair [s].
float64 closest_leg_time_s
# Its point on the terrain, world [m].
geometry_msgs/Point closest_leg_point_on_terrain
