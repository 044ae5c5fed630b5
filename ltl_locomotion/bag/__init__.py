"""rosbag2-compatible MCAP recording, replay, offline reading and the live Foxglove bridge.

Pure modules (no ROS imports): ``message_definitions``, ``qos_profiles``, ``bag_writer``,
``reader``, ``playback_schedule``. ROS shells: ``*_node.py``; command lines: ``record``,
``replay``, ``foxglove_bridge``.
"""
