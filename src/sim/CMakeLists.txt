# RGB-D simulation of the refuelling connector (issue 5).
set(VDOCK_RGBD_SOURCES rgbd_renderer.cc connector_trials.cc)
set(VDOCK_RGBD_TESTS rgbd_renderer_test.cc)

vdock_add_library(vdock_sim SOURCES ${VDOCK_RGBD_SOURCES}
  DEPS vdock_target vdock_camera vdock_geometry opencv_core)
vdock_add_test(sim_test SOURCES ${VDOCK_RGBD_TESTS} DEPS vdock_sim opencv_imgproc opencv_imgcodecs)
vdock_add_benchmark(sim_benchmark SOURCES rgbd_renderer_benchmark.cc DEPS vdock_sim)
# Detector and pose on rendered frames (links the perception layers, which come before sim).
vdock_add_test(connector_perception_test SOURCES connector_perception_test.cc
  DEPS vdock_sim vdock_estimate vdock_vision opencv_imgcodecs)
vdock_add_benchmark(connector_perception_benchmark SOURCES connector_perception_benchmark.cc
  DEPS vdock_sim vdock_estimate vdock_vision)
