vdock_add_library(vdock_camera SOURCES pinhole_camera.cc stereo_rig.cc sphere_silhouette.cc
  DEPS vdock_geometry opencv_core)
vdock_add_test(camera_test SOURCES pinhole_camera_test.cc stereo_rig_test.cc
  DEPS vdock_camera opencv_calib3d)
# Stereo calibration from board views (vdock calibrate-stereo): calib3d and OpenCV's
# contrib aruco module for ChArUco, kept out of vdock_camera so that the other layers do
# not link them.
vdock_add_library(vdock_calibration SOURCES stereo_calibration.cc
  DEPS vdock_camera vdock_core opencv_core opencv_imgproc opencv_calib3d opencv_aruco)
vdock_add_test(calibration_test SOURCES stereo_calibration_test.cc
  DEPS vdock_calibration opencv_imgcodecs)
