vdock_add_library(vdock_camera SOURCES pinhole_camera.cc stereo_rig.cc sphere_silhouette.cc
  DEPS vdock_geometry opencv_core)
vdock_add_test(camera_test SOURCES pinhole_camera_test.cc stereo_rig_test.cc
  DEPS vdock_camera opencv_calib3d)
