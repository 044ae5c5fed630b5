# Evidence of one robot step, published by controller_node at each touchdown (/controller/step_report).
# Computed by qp_controller/step_report.py; foothold positions are foot sphere centres, world frame.

# stamp: simulation time of the touchdown; frame_id: "world".
std_msgs/Header header
# Touchdowns since the walk began, this one included (StepBoundary.touchdown_index) [-].
uint32 touchdown_index
# Index k of the footstep in the walked plan (balance steps after the plan continue the count) [-].
uint32 step_index
# False for the steps in place the controller adds after the plan's last footstep.
bool planned_step
# "left_foot" or "right_foot": the foot that touched down.
string foot
# Where the plan put this foot and where it landed (world, sphere centre) [m].
geometry_msgs/Point planned_foothold
geometry_msgs/Point landed_foothold
# Horizontal and vertical distance between the two [m].
float64 foothold_error_horizontal_m
float64 foothold_error_vertical_m
# Landed sphere bottom above the terrain under its centre (0 on the level; > 0 on an edge above it) [m].
float64 landed_height_above_terrain_m
# Horizontal distance from each foot to the nearest point where the terrain leaves that foot's level
# (a riser, a side drop, an obstacle, the world edge), capped at edge_search_radius_m [m].
float64 landed_edge_distance_m
float64 stance_edge_distance_m
float64 edge_search_radius_m
# Lowest vertical clearance of the swing foot sphere over the terrain within its radius, between
# 15 % and 85 % of the swing (negative: below a terrain top, i.e. touching an edge); NaN without
# samples [m]. swing_min_clearance_phase: where in the swing it occurred [-].
float64 swing_min_clearance_m
float64 swing_min_clearance_phase
# Measured DCM minus the controller's nominal DCM of this step at touchdown (world xy) [m].
geometry_msgs/Vector3 dcm_error
float64 dcm_error_m
