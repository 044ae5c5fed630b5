cmake_minimum_required(VERSION 3.16)
project(ltl_locomotion_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Footstep.msg"
  "msg/FootstepPlan.msg"
  "msg/ComSample.msg"
  "msg/ComTrajectory.msg"
  "msg/PlannerStatus.msg"
  "msg/ControllerDiagnostics.msg"
  "msg/TaskProgress.msg"
  "msg/SimDiagnostics.msg"
  "msg/StepBoundary.msg"
  "msg/StepReport.msg"
  "msg/SimState.msg"
  DEPENDENCIES std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)

include(cmake/repair_wheel_python_includes.cmake)
repair_wheel_python_includes()

ament_package()
