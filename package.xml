<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ltl_locomotion</name>
  <version>0.1.0</version>
  <description>LTL-guided footstep/CoM planning (A* over automaton x keyframe primitives), a 1 kHz whole-body QP controller and a PyBullet simulator for a point-footed biped, as ROS 2 nodes with MCAP recording, replay and reports.</description>
  <maintainer email="maintainers@ltl-locomotion.dev">ltl_locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <depend>rclpy</depend>
  <depend>ltl_locomotion_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>builtin_interfaces</depend>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>proxsuite</exec_depend>
  <!-- pybullet, mcap and mcap-ros2-support have no rosdep keys in every distribution; they
       are installed from PyPI with the pins of requirements/lock.txt. -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
