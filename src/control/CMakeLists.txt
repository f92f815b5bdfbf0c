# Arm motion planning for docking (seed 003).
set(VDOCK_ARM_CONTROL_SOURCES
  quintic_time_scaling.cc
  arm_planner.cc)
set(VDOCK_ARM_CONTROL_TESTS
  arm_planner_test.cc)

vdock_add_library(vdock_control SOURCES ${VDOCK_ARM_CONTROL_SOURCES}
  DEPS vdock_vehicle vdock_geometry)
vdock_add_test(control_arm_test SOURCES ${VDOCK_ARM_CONTROL_TESTS} DEPS vdock_control)
