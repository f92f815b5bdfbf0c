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
// A coarse detection (edge_sigma_px > 0: a learned detector's own ellipse, whose size
// can be 10-40 % off on images unlike its training) with depth is first redone
// (ConnectorPose::edges says which):
//  a. the rim in the depth alone: the nearest surface under it (3rd percentile of the
//     depth within 1.2 of its rim ellipse), the RANSAC plane of the depth pixels from
//     3 mm before it to R + 3 mm behind it within 1.4 expected rim radii f R / z of its
//     centre (a plane that leaves the nearest points off, the tank behind, gives way to
//     the plane of the rest); that face's boundary pixels on the plane; the centre by
//     RANSAC over three-point circles within 12 % of the rim's or the bore's radius,
//     scored by the boundary points on either circle; then one centre for both circles
//     (as step 2 below), trimmed at 3 rms. Refused when the fitted rim or bore radius is
//     more than max_radius_error off the model's or the rim boundary covers fewer than
//     18 of 36 angle sectors. The detection: the model's circles about that centre on
//     that plane, projected, the coarse slots on them, edge_sigma_px the centre's
//     1 sigma (the fit's covariance times edge_correlation_points, half a depth
//     pixel, and the fit's residual rms times 36 / covered sectors for a boundary that
//     is not quite a circle, in quadrature) in pixels (edges "depth", depth_mode "circle");
//  b. the colour edges re-sought (refineConnectorDetection, either polarity) from that
//     rim, or without one from the coarse ellipse scaled to f R / z for the lower
//     quartile and the median of the depth inside it; taken (edges "reseeded") when the
//     refined rim's major semi-axis is within max_radius_error of f R / z and, with a
//     depth rim, its centre within max(2 px, 3 edge sigmas) of that rim's;
//  c. else the depth's rim (a) when there is one, else the coarse detection ("coarse").
// The pose then follows from the redone detection as below. The depth fixes the
// position; the slot turn stays the colour image's (step 3).
//
// With depth, the plane (depth_mode "plane", the result when it succeeds):
//  1. RANSAC plane fit (then least squares on the inliers) of the depth pixels on the
//     rim's front face, between the detected rim and bore ellipses: the face plane
//     n . p = d gives the axis z = n and the distance. When the tank face shows in a
//     ring round the connector (tank_ring_inner to tank_ring_outer rim radii), a
//     RANSAC plane of it gives the axis instead (the connector stands square on the
//     tank; ten times the pixels) and the rim pixels only the distance along it.
//  2. The sub-pixel rim and bore edge points cast onto that plane; one circle centre
//     shared by both (Gauss-Newton on the geometric distance): the origin.
//  3. The grey profile sampled round the circle midway between bore and rim, on the
//     plane and projected into the image: the model's slot pattern found in it in
//     either polarity (vision/slot_pattern.h) gives the rotation about z. When it is
//     not found (slot_reason says why) the colour pose's turn is kept and its sigma
//     is that of a turn unknown within the slot symmetry (symmetry / sqrt(12)).
// The plane is refused (depth_reason says why) when it has too few inliers or the
// fitted rim radius differs from the model's by more than max_radius_error.
//
// When the plane is refused, the colour-only pose is checked against the depth:
//  - scale: the depth pixels on the rim's front face (between the pose's projected rim
//    and bore) against the depth the pose predicts there. With at least
//    min_scale_pixels of them, a median residual within max(scale_tolerance_mm,
//    scale_tolerance * z) puts the depth's distance into the pose (the translation
//    scaled along its ray: depth_mode "scale"); a larger one refuses the pose
//    (detected = false, the reason gives both distances);
//  - with fewer rim pixels, the surface round the connector (an image ring of
//    tank_ring_inner..tank_ring_outer times the rim's image radius round the pose's
//    centre): a centre more than that tolerance behind the ring's median depth, or
//    more than the connector's height plus the tolerance in front of it, is refused
//    (the connector stands on the surface it is seen against); otherwise the
//    colour-only pose is reported (depth_mode "none", depth_reason says why).
// Either colour pose then takes its turn about the axis from the slots (step 3).
//
// A bore is a hole: with depth, the median depth of the pixels whose ray meets the
// reported face plane within 0.8 bore radii of its centre, minus the plane's depth
// there (bore_depth_mm), must be at least min_bore_depth slot depths (the slots are
// cut into the wall round the bore, so the bore is at least as deep) when at least
// min_scale_pixels of them have depth; else the pose is refused (a flat ring on the
// tank face, a decal, is not a connector).
//
// Without depth, a pose whose slots are not found is refused (a ring alone is not
// the connector).
//
// Uncertainty of every detected pose (1 sigma, PoseEstimate's convention: position as
// the norm of the translation's standard deviations, rotation about the worst axis):
//  - colour only: the PnP's Gauss-Newton covariance (J^T J)^-1 sigma_px^2, sigma_px =
//    max(pnp_sigma_floor_px, edge_sigma_px, reprojection rms * sqrt(2n / (2n - 6)));
//  - "scale": that covariance with the distance's variance replaced by the depth
//    median's, depth_sigma(z)^2 * depth_correlation_pixels / n;
//  - "plane": the circle fit's centre covariance (edge residual rms, one independent
//    point per edge_correlation_points; or, for a coarse detection, its
//    edge_sigma_px at the distance, for the centre as a whole), the plane offset's
//    variance from its depth
//    pixels, the axis from the plane's spread, the slot angle from the slot pattern;
// each in quadrature with a floor (position_sigma_floor_mm, rotation_sigma_floor_deg)
// for what the models leave out (edge bias, the depth's 1 mm steps). depth_sigma(z) =
// depth_noise_mm_at_1m * (z / 1 m)^2.
//
// Symmetric slots (three at 120 degrees) leave the rotation about z defined only up
// to the symmetry. vdock reports the equivalent pose whose connector x axis makes
// the smallest angle with the camera's x axis (canonicalConnectorPose).
//
// Cost: about 1-2 ms (plane fits over some thousand pixels, a few PnP calls); a coarse
// detection redone with the depth about 2 ms more.

#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "target/connector_model.h"
#include "vision/connector_detector.h"

namespace vdock {

struct ConnectorPoseOptions {
  bool use_depth = true;
  // A coarse detection (edge_sigma_px > 0) redone with the depth ("A coarse detection"
  // above); false: taken as it is.
  bool reseed_coarse_with_depth = true;
  int plane_ransac_iterations = 80;  // >= 1
  double plane_inlier_mm = 2.0;      // > 0
  int min_plane_inliers = 150;       // >= 3
  double max_radius_error = 0.10;    // (0, 1): relative, fitted rim radius vs model
  bool axis_from_tank_face = true;
  double tank_ring_inner = 1.6, tank_ring_outer = 3.0;  // rim radii, 1 < inner < outer
  double max_tank_tilt_deg = 3.0;                       // (0, 90): tank vs rim plane
  int min_scale_pixels = 30;               // >= 1: rim depth pixels to check or fuse the scale
  double scale_tolerance_mm = 5.0;         // >= 0: absolute part of the depth agreement
  double scale_tolerance = 0.03;           // >= 0: relative part (of the distance z)
  int min_surround_pixels = 200;           // >= 1: ring depth pixels for the surround test
  double min_bore_depth = 0.5;             // >= 0: in slot depths, see "A bore is a hole"
  double pnp_sigma_floor_px = 0.3;         // > 0
  double depth_noise_mm_at_1m = 4.2;       // > 0: one depth pixel's noise at 1 m (grows as z^2)
  double depth_correlation_pixels = 25.0;  // >= 1: depth pixels per independent sample
  double edge_correlation_points = 4.0;    // >= 1: edge points per independent one
  double position_sigma_floor_mm = 0.2;    // >= 0
  double rotation_sigma_floor_deg = 0.5;   // >= 0
  uint64_t seed = 1;

  // Empty when valid, else the first offending field and what it needs.
  std::string validate() const;
};

struct ConnectorPose {
  bool valid = false;     // a pose was computed (PnP succeeded)
  bool detected = false;  // valid and not refused by the depth: the pose to report
  std::string reason;     // why not detected ("" when detected)
  Eigen::Isometry3d T_camera_connector = Eigen::Isometry3d::Identity();
  bool depth_used = false;          // the depth set the distance (depth_mode plane or scale)
  std::string depth_mode = "none";  // "plane", "scale" or "none"
  std::string depth_reason;         // why the plane (and the scale) were not used
  // 1-sigma uncertainty of a detected pose (see above); NaN when not detected.
  double position_sigma_mm = std::numeric_limits<double>::quiet_NaN();
  double rotation_sigma_deg = std::numeric_limits<double>::quiet_NaN();
  Eigen::Isometry3d T_camera_connector_pnp = Eigen::Isometry3d::Identity();  // colour only
  double reprojection_rms_px = 0;                                            // of the PnP solution
  int plane_inliers = 0;
  double plane_rms_mm = 0;
  double rim_radius_mm = 0;  // fitted on the plane (depth path)
  bool axis_from_tank_face = false;
  std::string slot_reason;       // why the slots were not found ("" when found)
  double slot_significance = 0;  // of the slot pattern (vision/slot_pattern.h)
  double slot_ambiguity = 1;
  int scale_pixels = 0;            // rim depth pixels of the scale check
  double depth_minus_pose_mm = 0;  // their median residual, measured minus predicted
  double bore_depth_mm = std::numeric_limits<double>::quiet_NaN();  // see "A bore is a hole"
  // Where the rim and bore edges of the pose came from: "detector" (its measured
  // edges), "coarse" (a coarse detection's ellipse), "reseeded" (a coarse detection's
  // colour edges re-sought at the depth's rim size) or "depth" (the rim found in the
  // depth alone); see "A coarse detection" above.
  std::string edges;
};

// `image` is the colour (BGR) or grey image the detection came from; `depth` is
// CV_16UC1 in mm aligned to it (0 = no data), or empty for colour only. Throws
// InputError ("connector pose options") when options.validate() fails.
ConnectorPose estimateConnectorPose(const ConnectorDetection& detection, const cv::Mat& image,
                                    const cv::Mat& depth, const PinholeCamera& camera,
                                    const ConnectorModel& model,
                                    const ConnectorPoseOptions& options = {});

// Of the poses T * Rz(k * symmetry) that the slots cannot tell apart, the one whose
// x axis is closest to the camera's x axis.
Eigen::Isometry3d canonicalConnectorPose(const Eigen::Isometry3d& T_camera_connector,
                                         const ConnectorModel& model);

}  // namespace vdock
