# RGB-D simulation of the refuelling connector (issue 5).
set(VDOCK_RGBD_SOURCES rgbd_renderer.cc)
set(VDOCK_RGBD_TESTS rgbd_renderer_test.cc)

vdock_add_library(vdock_sim SOURCES ${VDOCK_RGBD_SOURCES}
  DEPS vdock_target vdock_camera opencv_core)
vdock_add_test(sim_test SOURCES ${VDOCK_RGBD_TESTS} DEPS vdock_sim opencv_imgproc opencv_imgcodecs)
vdock_add_benchmark(sim_benchmark SOURCES rgbd_renderer_benchmark.cc DEPS vdock_sim)
