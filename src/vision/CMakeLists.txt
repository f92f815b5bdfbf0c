#Classic detector of the refuelling connector(issue 5).
set(VDOCK_CONNECTOR_VISION_SOURCES connector_detector.cc dark_notches.cc)
    set(VDOCK_CONNECTOR_VISION_TESTS connector_detector_test.cc)

        vdock_add_library(vdock_vision SOURCES ${VDOCK_CONNECTOR_VISION_SOURCES} DEPS vdock_target
                              vdock_camera opencv_core opencv_imgproc opencv_imgcodecs)
            vdock_add_test(vision_test SOURCES ${VDOCK_CONNECTOR_VISION_TESTS} DEPS vdock_vision)
