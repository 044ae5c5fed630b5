# Planned CoM trajectory, sampled at a fixed period over the whole plan.

# stamp: simulation time at which the plan was produced; frame_id: "world".
std_msgs/Header header
# The LTL formula this trajectory satisfies.
string task
# Sampling period Delta t between consecutive samples [s].
float64 sample_period_s
# Samples in time order; samples[0].time_s == 0.
ComSample[] samples
