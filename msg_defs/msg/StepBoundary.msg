# Where the walking controller will stand at one of its next step boundaries: the touchdown at
# which a plan received now can still take over (docs/preemption.md). controller_node publishes it
# latched on /controller/step_boundary whenever it changes; planner_node plans a task that arrives
# mid-walk from it instead of from the environment's start pose.

# stamp: simulation time of the tick the prediction was made at; frame_id: "world".
std_msgs/Header header
# The task of the plan being walked, as received on /task.
string task
# Touchdowns since the walk started, counting this one (1: the walk's first step) [-].
uint32 touchdown_index
# Expected simulation time of the touchdown [s].
float64 touchdown_time_s
# The foot that touches down at the boundary and is the stance foot from then on: Footstep.LEFT (0)
# or Footstep.RIGHT (1).
uint8 stance_foot
# Predicted contact point of the stance foot on the ground, world [m].
geometry_msgs/Point stance_position
# Contact point of the other foot, on the ground at the boundary, world [m].
geometry_msgs/Point other_position
# Heading psi of the stance step about world +z [rad], counter-clockwise from world +x.
float64 heading_rad
# Planned CoM height above the stance foot [m].
float64 com_height_m
# Planned CoM speed along the heading while over the stance foot [m/s].
float64 com_speed_mps
