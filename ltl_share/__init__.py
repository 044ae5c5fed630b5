"""The files ltl_locomotion ships (config/, the robot's URDF) and where to find them: the bottom layer.

Every package reads its data through ``ltl_share.paths``; it stands on pathlib alone, so the pure
cores, the ROS shells and the tools may all import it (docs/architecture.md).
"""
