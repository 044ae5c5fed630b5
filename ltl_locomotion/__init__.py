"""Tools of the ltl_locomotion ROS 2 package: launcher, bag recording/replay, reports, task sender."""
