set(VDOCK_IMAGE_IO_SOURCES image_source.cc marker_overlay.cc live_source.cc stereo_source.cc)
vdock_add_library(vdock_io SOURCES ${VDOCK_IMAGE_IO_SOURCES}
  DEPS vdock_camera vdock_target vdock_core opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio Threads::Threads)
vdock_add_test(io_test SOURCES image_source_test.cc live_source_test.cc DEPS vdock_io)
target_include_directories(io_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# MAVLink v2 (the vehicle transport): the codec (pure) and its links (POSIX UDP, serial).
# Its own target: it depends on core only, no OpenCV.
set(VDOCK_MAVLINK_SOURCES mavlink/mavlink_frame.cc mavlink/mavlink_messages.cc
  mavlink/mavlink_link.cc)
vdock_add_library(vdock_mavlink SOURCES ${VDOCK_MAVLINK_SOURCES} DEPS vdock_core)
vdock_add_test(mavlink_test SOURCES mavlink/mavlink_codec_test.cc mavlink/mavlink_link_test.cc
  DEPS vdock_mavlink)
