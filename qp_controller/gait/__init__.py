"""The gait around the QP: swing references, plan conversion, offline checks (pure, no ROS)."""
