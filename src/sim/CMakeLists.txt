vdock_add_library(vdock_sim SOURCES scene.cc water_optics.cc led_model.cc camera_sensor.cc
  forward_scatter.cc stereo_renderer.cc seed_fitness.cc water_calibration.cc
  DEPS vdock_target vdock_camera vdock_geometry vdock_core opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
# The renderer's pixel loops: no errno from sqrt so that they vectorise.
target_compile_options(vdock_sim PRIVATE -O3 -fno-math-errno)
vdock_add_test(sim_test SOURCES scene_test.cc stereo_renderer_test.cc seed_fitness_test.cc
  DEPS vdock_sim opencv_imgcodecs)
vdock_add_benchmark(sim_benchmark SOURCES stereo_renderer_benchmark.cc DEPS vdock_sim)
