vdock_add_library(vdock_control SOURCES relative_pose.cc seed_p_controller.cc
  docking_state_machine.cc docking_scenario.cc docking_loop.cc DEPS vdock_vehicle vdock_geometry vdock_core)
vdock_add_test(control_test SOURCES relative_pose_test.cc docking_state_machine_test.cc
  docking_scenario_test.cc docking_loop_test.cc
  DEPS vdock_control)
vdock_add_benchmark(docking_loop_benchmark SOURCES docking_loop_benchmark.cc DEPS vdock_control)
