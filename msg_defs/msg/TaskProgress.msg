# Runtime verification of the task on the measured CoM trace (ground truth /sim/com).

string PENDING = "pending"
string SATISFIED = "satisfied"
string VIOLATED = "violated"

# stamp: simulation time of the CoM sample last read; frame_id: "world".
std_msgs/Header header
# The LTL formula being monitored.
string task
# Automaton state after reading the labels of the measured CoM trace so far [-].
uint32 automaton_state
# Level set index of automaton_state (0 = accepting); -1 for a sink state [-].
int32 level
# One of the constants above: satisfied once an accepting state is held at a step boundary,
# violated once a sink is entered.
string verdict
# Labels (task propositions) true at the last measured CoM sample.
string[] labels
