set(VDOCK_IMAGE_IO_SOURCES image_source.cc marker_overlay.cc live_source.cc stereo_source.cc)
vdock_add_library(vdock_io SOURCES ${VDOCK_IMAGE_IO_SOURCES}
  DEPS vdock_camera vdock_target vdock_core opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio Threads::Threads)
vdock_add_test(io_test SOURCES image_source_test.cc live_source_test.cc DEPS vdock_io)
target_include_directories(io_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
