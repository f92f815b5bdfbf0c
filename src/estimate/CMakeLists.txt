# Stereo marker pose: the RM-GA (fitness, GA, refiners, estimator) and the blob baseline.
set(VDOCK_MARKER_ESTIMATE_SOURCES
  rmga/marker_fitness.cc rmga/genetic_search.cc rmga/pose_refiner.cc rmga/centroid_refiner.cc
  rmga/sphere_image_centre.cc rmga/sphere_centre_pull_in.cc rmga/sphere_axis_rotation.cc rmga/sphere_contrast.cc rmga/sphere_rim.cc
  rmga/pose_verification.cc rmga/pose_hypotheses.cc rmga/fitness_map.cc
  rmga/rmga_search.cc rmga/rmga_refinement.cc rmga/rmga_rotation.cc
  rmga/rmga_blob_consistency.cc rmga/rmga_detection.cc rmga/rmga_verification.cc rmga/rmga_tracking.cc
  rmga/rmga_estimator.cc blob_triangulation.cc blob_estimator.cc)
# Pose estimation: PnP solvers, circle pose, hand-eye calibration (seed 003).
set(VDOCK_PNP_SOURCES
  pnp_dlt.cc
  pnp_sqpnp.cc
  pnp_refine.cc
  camera_pose_from_points.cc
  circle_pose_from_ellipse.cc)
set(VDOCK_HANDEYE_SOURCES
  hand_eye_tcp_touch.cc
  hand_eye_motions.cc
  hand_eye_park_martin.cc
  hand_eye_tsai.cc
  hand_eye_pose_list.cc)
# Connector pose from a detection and the depth image (seed 003).
set(VDOCK_CONNECTOR_POSE_SOURCES connector_pose.cc)
# The AprilTag 3 baseline: a tag on the marker box face, left image only.
set(VDOCK_APRILTAG_SOURCES apriltag_estimator.cc)
set(VDOCK_PNP_TESTS
  connector_pose_test.cc
  pnp_test.cc
  circle_pose_from_ellipse_test.cc
  hand_eye_test.cc)

vdock_add_library(vdock_estimate
  SOURCES ${VDOCK_MARKER_ESTIMATE_SOURCES} ${VDOCK_PNP_SOURCES} ${VDOCK_HANDEYE_SOURCES}
          ${VDOCK_CONNECTOR_POSE_SOURCES} ${VDOCK_APRILTAG_SOURCES}
  DEPS vdock_vision vdock_camera vdock_target vdock_geometry vdock_core opencv_core opencv_calib3d
       opencv_imgproc vdock::apriltag)
vdock_add_test(estimate_pnp_test SOURCES ${VDOCK_PNP_TESTS} DEPS vdock_estimate opencv_imgproc)
vdock_add_benchmark(pnp_benchmark SOURCES pnp_benchmark.cc DEPS vdock_estimate opencv_calib3d)
