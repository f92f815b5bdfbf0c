vdock_add_library(vdock_geometry SOURCES se3.cc chromosome.cc DEPS vdock_core Eigen3::Eigen)
vdock_add_test(geometry_test SOURCES se3_test.cc chromosome_test.cc DEPS vdock_geometry)
