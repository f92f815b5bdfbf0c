# ROV docking (seed 000): relative pose, seed P controller, docking state machine,
# scenarios and the closed loop.
set(VDOCK_ROV_CONTROL_SOURCES relative_pose.cc seed_p_controller.cc
  docking_state_machine.cc relative_pose_tracker.cc docking_scenario.cc dock_tolerance.cc docking_loop.cc
  live_docking_loop.cc)
set(VDOCK_ROV_CONTROL_TESTS relative_pose_test.cc docking_state_machine_test.cc
  relative_pose_tracker_test.cc docking_scenario_test.cc docking_loop_test.cc
  dock_tolerance_test.cc live_docking_loop_test.cc)
# Arm motion planning for docking (seed 003).
set(VDOCK_ARM_CONTROL_SOURCES
  quintic_time_scaling.cc
  arm_planner.cc)
set(VDOCK_ARM_CONTROL_TESTS
  arm_planner_test.cc)

vdock_add_library(vdock_control SOURCES ${VDOCK_ROV_CONTROL_SOURCES} ${VDOCK_ARM_CONTROL_SOURCES}
  DEPS vdock_vehicle vdock_geometry vdock_core)
vdock_add_test(control_test SOURCES ${VDOCK_ROV_CONTROL_TESTS} DEPS vdock_control)
vdock_add_test(control_arm_test SOURCES ${VDOCK_ARM_CONTROL_TESTS} DEPS vdock_control)
vdock_add_benchmark(docking_loop_benchmark SOURCES docking_loop_benchmark.cc DEPS vdock_control)
