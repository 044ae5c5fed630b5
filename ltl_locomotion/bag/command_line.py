"""Splitting a command line into the tool's own arguments and ROS arguments.

rclpy's ``remove_ros_args`` also strips legacy ``FROM:=TO`` remaps given outside
``--ros-args``, which would swallow ``ltl_replay --remap FROM:=TO``; and rcl applies such
legacy remaps to the node. So only what follows ``--ros-args`` (up to ``--``) goes to ROS.
"""

from typing import List, Sequence, Tuple

ROS_ARGS_START = "--ros-args"
ROS_ARGS_END = "--"


def split_ros_args(argv: Sequence[str]) -> Tuple[List[str], List[str]]:
    """(tool arguments, ROS arguments including the ``--ros-args`` flags) of ``argv``."""
    tool_args: List[str] = []
    ros_args: List[str] = []
    inside = False
    for argument in argv:
        if argument == ROS_ARGS_START:
            inside = True
            ros_args.append(argument)
        elif inside and argument == ROS_ARGS_END:
            inside = False
        elif inside:
            ros_args.append(argument)
        else:
            tool_args.append(argument)
    return tool_args, ros_args
