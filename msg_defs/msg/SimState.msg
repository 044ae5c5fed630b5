# One lockstep tick of the simulator in one message: everything controller_node reads (/sim/state,
# every tick). sim_node publishes the same values in standard types (/joint_states, /sim/odom,
# /sim/com, /sim/contacts/*) every state_topics_period_ticks ticks, for other readers.

# stamp: simulation time of tick k (k * 1 ms); frame_id: "world".
std_msgs/Header header
# Joint names; the three arrays below follow this order.
string[] joint_names
# Joint positions [rad].
float64[] joint_positions_rad
# Joint velocities [rad/s].
float64[] joint_velocities_rad_s
# Torques applied on the tick that led here [N m] (0 before the first command).
float64[] joint_efforts_nm
# Base pose in world: position [m], orientation as a unit quaternion.
geometry_msgs/Pose base_pose_in_world
# Base twist in the base frame (REP 105, as /sim/odom): linear [m/s], angular [rad/s].
geometry_msgs/Twist base_twist_in_base
# Whole-body centre of mass in world [m].
geometry_msgs/Point com_position_in_world
# Total contact force on the left foot, world, zero without contact [N].
geometry_msgs/Vector3 left_foot_force_in_world
# Total contact force on the right foot, world, zero without contact [N].
geometry_msgs/Vector3 right_foot_force_in_world
