"""Only what follows --ros-args is handed to ROS; legacy FROM:=TO values stay with the tool."""

from ltl_locomotion.bag.command_line import split_ros_args


def test_remap_value_outside_ros_args_stays_with_the_tool():
    tool, ros = split_ros_args(["bag.mcap", "--remap", "/a:=/b", "--ros-args", "-r", "__node:=replay", "--", "--loop"])
    assert tool == ["bag.mcap", "--remap", "/a:=/b", "--loop"]
    assert ros == ["--ros-args", "-r", "__node:=replay"]


def test_no_ros_args():
    assert split_ros_args(["--output", "x.mcap"]) == (["--output", "x.mcap"], [])
