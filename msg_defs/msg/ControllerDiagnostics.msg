# Per-tick diagnostics of the whole-body QP controller (paper eq. (15)).

# stamp: simulation time of the tick this report answers; frame_id: "world".
std_msgs/Header header
# Wall-clock time of the ProxSuite solve alone [s].
float64 qp_solve_time_s
# Wall-clock time of the whole tick: model update + QP build + solve [s].
float64 tick_compute_time_s
# Solver iterations used by the solve [-].
uint32 qp_iterations
# Solver status translated by the adapter (qp_controller/solve.py): "solved", "max_iterations",
# "primal_infeasible", "dual_infeasible", "not_run", "not_finite" (NaN/inf in the problem or the
# solution), "solver_error" (ProxSuite raised).
string solver_status
# True when the torques sent this tick are the documented safe command instead of the QP solution.
bool safe_command_active
# Total number of ticks on which the safe command was sent since start [-].
uint64 safe_command_count
# Planned minus measured CoM position in world [m].
geometry_msgs/Vector3 com_position_error
# Planned minus measured CoM velocity in world [m/s].
geometry_msgs/Vector3 com_velocity_error
# Euclidean distance between the planned and measured swing-foot position in world [m].
float64 swing_foot_error_m
# Euclidean distance between the planned and the actual stance foot at touchdown [m].
float64 foot_placement_error_m
# Index k of the step being executed [-].
uint32 step_index
# Gait phase: "stop", "single_support_left", "single_support_right", "done", "fallen".
string phase
