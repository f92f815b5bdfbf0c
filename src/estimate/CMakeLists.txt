#Connector pose from a detection and the depth image(issue 5).
set(VDOCK_CONNECTOR_POSE_SOURCES connector_pose.cc)
    set(VDOCK_CONNECTOR_POSE_TESTS connector_pose_test.cc)

        vdock_add_library(vdock_estimate SOURCES ${VDOCK_CONNECTOR_POSE_SOURCES} DEPS vdock_vision
                              vdock_camera vdock_target opencv_calib3d opencv_imgproc)
            vdock_add_test(estimate_test SOURCES ${VDOCK_CONNECTOR_POSE_TESTS} DEPS vdock_estimate)
