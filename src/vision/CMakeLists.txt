# Label maps and colour blobs for the stereo marker (seeds 000/002).
set(VDOCK_LABEL_VISION_SOURCES label_map.cc color_blobs.cc)
# Classic detector of the refuelling connector (seed 003).
set(VDOCK_CONNECTOR_VISION_SOURCES connector_detector.cc slot_pattern.cc connector_projection.cc)
set(VDOCK_VISION_TESTS label_map_test.cc color_blobs_test.cc connector_detector_test.cc slot_pattern_test.cc)

vdock_add_library(vdock_vision SOURCES ${VDOCK_LABEL_VISION_SOURCES} ${VDOCK_CONNECTOR_VISION_SOURCES}
  DEPS vdock_target vdock_camera opencv_core opencv_imgproc opencv_imgcodecs)
vdock_add_test(vision_test SOURCES ${VDOCK_VISION_TESTS} DEPS vdock_vision)
