# State of the planner for the most recent task received on /task.

string PLANNING = "planning"
string SUCCEEDED = "succeeded"
string INFEASIBLE = "infeasible"
string REJECTED = "rejected"
string FAILED = "failed"
string PREEMPTED = "preempted"

# stamp: simulation time of this status update; frame_id: unused (empty).
std_msgs/Header header
# One of the constants above.
string state
# Human-readable reason: the column of a syntax error, the unknown propositions and the known ones,
# why the task is infeasible, or a summary of the plan.
string detail
# The LTL formula this status is about, exactly as received.
string task
# Plan cost of paper eq. (4) [-, metres plus weighted input terms]; +inf when there is no plan.
float64 cost
# Search nodes expanded by A* [-].
uint64 expanded_nodes
# Wall-clock time spent translating and searching [s].
float64 planning_time_s
# Number of steps K in the plan [-]; 0 when there is no plan.
uint32 num_steps
