"""The node graph's contract: every topic's name, message type, QoS profile and publishing node.

docs/graph.md describes the graph; this module is what the code reads. The nodes create their
publishers and subscriptions from these Topics, the launcher waits for the recorder on them, and
``ltl_report`` reads a bag by them, so a topic renamed or re-typed here is renamed everywhere (the
tests name the topics literally, to check this contract from outside).

It belongs to the ROS runtime (pyproject.toml, contract ``layers``): the node shells stand on it,
and the tools above them read it; it imports rclpy's QoS and the message packages, never a core.
"""

from dataclasses import dataclass

from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from nav_msgs.msg import Path as PathMessage
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from ltl_locomotion_msgs.msg import (
    ComTrajectory,
    ControllerDiagnostics,
    FootstepPlan,
    PlannerStatus,
    SimDiagnostics,
    SimState,
    StepBoundary,
    StepReport,
    TaskProgress,
)

# Every pose, point and wrench of the graph is in this frame; the base twist is in the base frame.
WORLD_FRAME_ID = "world"
BASE_FRAME_ID = "base"
# The feet whose contact wrenches sim_node publishes, one topic each.
CONTACT_FEET = ("left_foot", "right_foot")

# The lockstep topics: reliable, keep last, so no tick's message is dropped between two processes.
LOCKSTEP_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
# Latched: a late joiner gets the latest plan, boundary or environment.
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Status keeps a history of 100: a burst of tasks (each answered twice) must not overwrite statuses a
# reliable reader has not acknowledged yet, and a late `ltl_send_task` still sees its task's states.
STATUS_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# planner_node's /task subscription: reliable, volatile like the default QoS of `ros2 topic pub`
# (compatible with it); every task is kept until the executor takes it, since a history of 100 once
# overflowed in a burst and lost tasks without a status.
TASK_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
# Reliable with a deep history: one message per step, none may be lost to a slow recorder; also
# task_monitor's reading of the 1 kHz streams, which it takes in bursts.
STREAM_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
# What rclpy makes of a plain depth of 10 (reliable, volatile, keep last 10): the lockstep's profile.
DEFAULT_QOS = LOCKSTEP_QOS
# The launcher's readers of latched state: a few latched samples are enough to decide a run.
WATCH_LATCHED_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.TRANSIENT_LOCAL)


@dataclass(frozen=True)
class Topic:
    """One topic of the graph.

    name: the ROS topic name.
    message_type: the message class (its ``__name__`` is the .msg name).
    qos: the profile of the node that owns the topic: its publisher's, or for /task the planner's
        subscription; a reader that needs another profile says why where it subscribes.
    publisher: the node of the graph that publishes it, None for /task (a user, ltl_launch or
        ltl_send_task).
    """

    name: str
    message_type: type
    qos: QoSProfile
    publisher: str | None


TASK = Topic("/task", String, TASK_QOS, None)
PLANNER_STATUS = Topic("/planner/status", PlannerStatus, STATUS_QOS, "planner_node")
PLAN_FOOTSTEPS = Topic("/plan/footsteps", FootstepPlan, LATCHED_QOS, "planner_node")
PLAN_COM_TRAJECTORY = Topic("/plan/com_trajectory", ComTrajectory, LATCHED_QOS, "planner_node")
PLAN_COM_PATH = Topic("/plan/com_path", PathMessage, LATCHED_QOS, "planner_node")
VIZ_ENVIRONMENT = Topic("/viz/environment", MarkerArray, LATCHED_QOS, "planner_node")
VIZ_PLAN = Topic("/viz/plan", MarkerArray, LATCHED_QOS, "planner_node")
# JSON {"name", "path"} of the loaded world, so a bag names it and `ltl_report` needs no --env.
PLANNER_ENVIRONMENT = Topic("/planner/environment", String, LATCHED_QOS, "planner_node")

# The one message per tick the controller waits for (the lockstep state); the standard topics
# below carry the same values every sim_node state_topics_period_ticks, /clock every clock_period_ticks.
SIM_STATE = Topic("/sim/state", SimState, LOCKSTEP_QOS, "sim_node")
CLOCK = Topic("/clock", Clock, LOCKSTEP_QOS, "sim_node")
JOINT_STATES = Topic("/joint_states", JointState, LOCKSTEP_QOS, "sim_node")
SIM_ODOM = Topic("/sim/odom", Odometry, LOCKSTEP_QOS, "sim_node")
SIM_COM = Topic("/sim/com", PointStamped, LOCKSTEP_QOS, "sim_node")
SIM_CONTACTS = {foot: Topic(f"/sim/contacts/{foot}", WrenchStamped, LOCKSTEP_QOS, "sim_node")
                for foot in CONTACT_FEET}
SIM_DIAGNOSTICS = Topic("/sim/diagnostics", SimDiagnostics, DEFAULT_QOS, "sim_node")

CONTROLLER_EFFORT = Topic("/controller/effort", JointState, LOCKSTEP_QOS, "controller_node")
CONTROLLER_DIAGNOSTICS = Topic("/controller/diagnostics", ControllerDiagnostics, LOCKSTEP_QOS, "controller_node")
CONTROLLER_STEP_BOUNDARY = Topic("/controller/step_boundary", StepBoundary, LATCHED_QOS, "controller_node")
CONTROLLER_STEP_REPORT = Topic("/controller/step_report", StepReport, STREAM_QOS, "controller_node")

TASK_PROGRESS = Topic("/task/progress", TaskProgress, DEFAULT_QOS, "task_monitor")

# Every topic of the graph, in the order of docs/graph.md's table.
TOPICS = (
    TASK, PLANNER_STATUS, PLAN_FOOTSTEPS, PLAN_COM_TRAJECTORY, PLAN_COM_PATH, VIZ_ENVIRONMENT, VIZ_PLAN,
    PLANNER_ENVIRONMENT, SIM_STATE, CLOCK, JOINT_STATES, SIM_ODOM, SIM_COM, *SIM_CONTACTS.values(), SIM_DIAGNOSTICS,
    CONTROLLER_EFFORT, CONTROLLER_DIAGNOSTICS, CONTROLLER_STEP_BOUNDARY, CONTROLLER_STEP_REPORT, TASK_PROGRESS,
)
