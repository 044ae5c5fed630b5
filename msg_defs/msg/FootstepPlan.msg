# Sequence of stance feet p_0 .. p_K produced by the LTL planner.

# stamp: simulation time at which the plan was produced; frame_id: "world".
std_msgs/Header header
# The LTL formula this plan satisfies, as received on /task.
string task
# Stance feet in execution order; footsteps[0] is the initial stance foot p_0.
Footstep[] footsteps
