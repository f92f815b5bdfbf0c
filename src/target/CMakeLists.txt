vdock_add_library(vdock_target SOURCES marker_model.cc connector_model.cc DEPS vdock_geometry)
vdock_add_test(target_test SOURCES marker_model_test.cc connector_model_test.cc DEPS vdock_target)
