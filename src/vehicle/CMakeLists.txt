# ROV (seed 000): BlueROV2 Heavy 4-DOF dynamics and thrusters.
set(VDOCK_ROV_SOURCES rov_dynamics.cc thruster_curve.cc navigation_sensors.cc
  manual_control_mapping.cc mavlink_vehicle.cc ardusub_stand_in.cc simulated_ardusub.cc)
set(VDOCK_ROV_TESTS rov_dynamics_test.cc thruster_curve_test.cc navigation_sensors_test.cc)
# Arm (seed 003): Aubo-i10 kinematics, inverse kinematics, flange mounts.
set(VDOCK_ARM_SOURCES
  arm_kinematics.cc
  aubo_i10.cc
  aubo_i10_inverse_kinematics.cc
  damped_least_squares_ik.cc)
set(VDOCK_ARM_TESTS
  arm_kinematics_test.cc
  aubo_i10_inverse_kinematics_test.cc)

vdock_add_library(vdock_vehicle SOURCES ${VDOCK_ROV_SOURCES} ${VDOCK_ARM_SOURCES}
  DEPS vdock_mavlink vdock_geometry vdock_core Threads::Threads)
vdock_add_test(vehicle_test SOURCES ${VDOCK_ROV_TESTS} DEPS vdock_vehicle)
# The MAVLink vehicle and the ArduSub stand-in (real UDP sockets on localhost).
vdock_add_test(vehicle_mavlink_test SOURCES mavlink_vehicle_test.cc DEPS vdock_vehicle)
vdock_add_test(vehicle_arm_test SOURCES ${VDOCK_ARM_TESTS} DEPS vdock_vehicle)
vdock_add_benchmark(aubo_i10_ik_benchmark SOURCES aubo_i10_ik_benchmark.cc DEPS vdock_vehicle)
