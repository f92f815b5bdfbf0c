#pragma once
// Pose of the refuelling connector in the camera frame, T_camera_connector, from a
// classic (or learned) detection and, when there is one, the aligned depth image.
//
// Colour only (PnP): the slot centre lines where they meet the rim and the bore edge
// give 2 * n_slots 2D-3D correspondences on the front face (z = 0); for each cyclic
// assignment of detected slots to model slots, cv::solvePnP (SOLVEPNP_SQPNP) then
// cv::solvePnPRefineLM; the assignment with the least reprojection error wins. The
// slots make the correspondences unique, which removes the two-fold ambiguity of a
// circle's pose.
//
// With depth (fused, the result when it succeeds):
//  1. RANSAC plane fit (then least squares on the inliers) of the depth pixels on the
//     rim's front face, between the detected rim and bore ellipses: the face plane
//     n . p = d gives the axis z = n and the distance. When the tank face shows in a
//     ring round the connector (1.6 to 3 rim radii), a RANSAC plane of it gives the
//     axis instead (the connector stands square on the tank; ten times the pixels,
//     so the 1 mm depth steps average out: axis error ~0.02 deg instead of ~0.1),
//     and the rim pixels only the distance along it.
//  2. The sub-pixel rim and bore edge points cast onto that plane; one circle centre
//     shared by both (Gauss-Newton on the geometric distance): the origin. Edge bias
//     (a bright rim reads slightly larger) moves the radii, not the centre.
//  3. The grey profile sampled round the circle midway between bore and rim, on the
//     plane and projected into the image: its dark notches are the slots, and their
//     mean angle against the model's slot angles gives the rotation about z.
// The depth result is refused (the PnP one is kept) when the plane has too few
// inliers or the fitted rim radius differs from the model's by more than 10 %.
//
// Symmetric slots (three at 120 degrees) leave the rotation about z defined only up
// to the symmetry. vdock reports the equivalent pose whose connector x axis makes
// the smallest angle with the camera's x axis (canonicalConnectorPose).
//
// Cost: about 1-2 ms (plane fits over some thousand pixels, a few PnP calls).

#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "target/connector_model.h"
#include "vision/connector_detector.h"

namespace vdock {

struct ConnectorPoseOptions {
  bool use_depth = true;
  int plane_ransac_iterations = 80;
  double plane_inlier_mm = 2.0;
  int min_plane_inliers = 150;
  double max_radius_error = 0.10;  // relative, fitted rim radius vs model
  // Axis from the tank face in a ring of tank_ring_inner..tank_ring_outer rim radii
  // (used when it has enough inliers and is within max_tank_tilt_deg of the rim's plane).
  bool axis_from_tank_face = true;
  double tank_ring_inner = 1.6, tank_ring_outer = 3.0;
  double max_tank_tilt_deg = 3.0;
  uint64_t seed = 1;
};

struct ConnectorPose {
  bool valid = false;
  Eigen::Isometry3d T_camera_connector = Eigen::Isometry3d::Identity();
  bool depth_used = false;
  Eigen::Isometry3d T_camera_connector_pnp = Eigen::Isometry3d::Identity();  // colour only
  double reprojection_rms_px = 0;                                            // of the PnP solution
  int plane_inliers = 0;
  double plane_rms_mm = 0;
  double rim_radius_mm = 0;  // fitted on the plane (depth path)
  bool axis_from_tank_face = false;
};

// `image` is the colour (BGR) or grey image the detection came from; `depth` is
// CV_16UC1 in mm aligned to it (0 = no data), or empty for colour only.
ConnectorPose estimateConnectorPose(const ConnectorDetection& detection, const cv::Mat& image,
                                    const cv::Mat& depth, const PinholeCamera& camera,
                                    const ConnectorModel& model,
                                    const ConnectorPoseOptions& options = {});

// Of the poses T * Rz(k * symmetry) that the slots cannot tell apart, the one whose
// x axis is closest to the camera's x axis.
Eigen::Isometry3d canonicalConnectorPose(const Eigen::Isometry3d& T_camera_connector,
                                         const ConnectorModel& model);

}  // namespace vdock
