set(VDOCK_IMAGE_IO_SOURCES image_source.cc marker_overlay.cc)
vdock_add_library(vdock_io SOURCES ${VDOCK_IMAGE_IO_SOURCES}
  DEPS vdock_camera vdock_target vdock_core opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
vdock_add_test(io_test SOURCES image_source_test.cc DEPS vdock_io)
