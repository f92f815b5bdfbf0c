set(VDOCK_LABEL_VISION_SOURCES label_map.cc color_blobs.cc)
vdock_add_library(vdock_vision SOURCES ${VDOCK_LABEL_VISION_SOURCES}
  DEPS vdock_target vdock_camera opencv_core opencv_imgproc)
vdock_add_test(vision_test SOURCES label_map_test.cc DEPS vdock_vision)
