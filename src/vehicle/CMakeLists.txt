vdock_add_library(vdock_vehicle SOURCES rov_dynamics.cc thruster_curve.cc DEPS vdock_geometry)
vdock_add_test(vehicle_test SOURCES rov_dynamics_test.cc thruster_curve_test.cc DEPS vdock_vehicle)
