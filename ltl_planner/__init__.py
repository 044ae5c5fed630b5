"""LTL task planning for a biped: automaton translation, keyframe motion primitives and A*.

Pure Python + numpy; nothing here imports ROS except the ``*_node.py`` shells.
"""
