# The learned connector detector (issue 5): a small CNN in libtorch (CPU), its
# training, and its refinement by the classic detector's edge search. Only the .cc
# files of this layer include libtorch (slow to compile); its headers do not.
find_package(Torch REQUIRED)
set(VDOCK_LEARN_SOURCES connector_net.cc learned_connector_detector.cc connector_detector_training.cc)
vdock_add_library(vdock_learn SOURCES ${VDOCK_LEARN_SOURCES}
  DEPS vdock_vision vdock_target vdock_core opencv_core opencv_imgproc)
target_link_libraries(vdock_learn PRIVATE ${TORCH_LIBRARIES})
target_compile_definitions(vdock_learn PRIVATE VDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# libtorch's headers warn under -Wpedantic; they are system headers here.
get_target_property(VDOCK_TORCH_INCLUDES torch INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(vdock_learn SYSTEM PRIVATE ${VDOCK_TORCH_INCLUDES})
# Rendered frames (vdock_sim) and the pose (vdock_estimate) come from later layers.
vdock_add_test(learn_test SOURCES learned_connector_detector_test.cc
  DEPS vdock_learn vdock_sim vdock_estimate vdock_vision)
vdock_add_benchmark(learned_connector_benchmark SOURCES learned_connector_benchmark.cc
  DEPS vdock_learn vdock_sim vdock_estimate)
