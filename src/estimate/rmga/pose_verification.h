#pragma once
// Verification of a marker pose against the two frames: does the pose explain both
// images? The stage that decides `detected` (issue: a confident wrong pose is the
// worst output an estimator can give).
//
// For every sphere and view the pose predicts the image's centre and radius
// (sphere_image_centre.h). A view is *expected* when the sphere's disc, grown by
// margin_radii, lies inside the image and clear of every other sphere's disc; only
// expected views are required, nothing is assumed of the others (cut by a border,
// occluded, out of view). A view cut by a border (centre partial_margin_radii inside,
// clear of the other discs) is used when its visible rim is followed and identified
// (fitRimCircle's fit needs half the outline), never required. In each expected view
// the sphere is located on its rim
// around the prediction (sphere_rim.h, fitRimCircle; with rim_centres), else by its
// contrast with its surroundings within reach_radii of the prediction
// (sphere_contrast.h: inside minus ring in linear light, significance against the
// ring's own pixel noise, the difference's colour), and the contrast is measured at
// the centre found. The pose is then tested on what was found:
//   1. every expected view located (significance >= min_significance, colour >=
//      min_colour and above every other class's membership of the same colour: the
//      sphere is identified; a rim-located sphere darker than its ring may pass on its
//      chromaticity instead, by the same three tests; a clipped rim-located LED whose
//      colour no class claims, by its place, when another sphere is identified by
//      colour and the layout admits no rigid motion that keeps the identified spheres
//      and swaps the others to within two radii); otherwise not verified, the reason
//      names sphere and view;
//   2. at least min_spheres spheres located, min_stereo_spheres of them in both views;
//   3. the located centres fit one pose P: with each centre's localisation error
//      sigma_i^2 = centre_sigma_floor_px^2 + (k * radius_i)^2 + e_i^2, where for a rim
//      centre k = rim_sigma_per_radius and e_i the rim fit's standard error, and for a
//      contrast centre k = centre_sigma_per_radius and e_i = centre_sigma_noise_gain *
//      radius_i / significance_i (the pixel noise around the sphere over its contrast),
//      P fitted to them (Levenberg-Marquardt on the reprojection of the sphere images'
//      centres, from the given pose) has chi^2 = sum |r_i / sigma_i|^2
//      within the chi-square quantile 1 - chi2_false_alarm for 2 n - 6 degrees of
//      freedom, and no centre off by more than max_normalised_residual sigmas;
//   4. P's covariance from the fit's Jacobian (Gauss-Newton, (J^T W J)^-1, scaled by
//      chi^2 / dof when that exceeds 1) in (marker origin in the left camera frame, mm;
//      rotation about the origin, rad);
//   5. the given pose lies within 3 of P's position sigmas and max_correction_mm of P,
//      and within 3 of its rotation sigmas (root of the rotation block's trace) and
//      max_correction_deg of P's attitude;
//   6. P's position sigma is at most max_position_sigma_mm (a detection must be right
//      to 20 mm: 3 sigma).
// The given pose is reported (the refiners' pose is more precise than the located
// centres), with P's covariance as its uncertainty.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "estimate/pose_estimate.h"
#include "target/marker_model.h"

namespace vdock {

struct VerificationOptions {
  double margin_radii = 0.3;              // [0, 2]: clearance of an expected disc, in radii
  double reach_radii = 1.0;               // (0, 3]: search radius around the prediction
  double min_significance = 5.0;          // > 0: contrast in noise sigmas (one-sided)
  double min_colour = 0.25;               // [0, 1]: contrastColourMembership of the colour evidence
  double centre_sigma_floor_px = 0.4;     // > 0: localisation error floor (px)
  double centre_sigma_per_radius = 0.06;  // >= 0: localisation error per image radius
  double centre_sigma_noise_gain = 1.0;   // >= 0: radii of error per unit of 1/significance
  double max_normalised_residual = 4.0;   // > 0: largest |r_i| / sigma_i
  double chi2_false_alarm = 1e-3;         // (0, 0.5): false rejection rate of the chi^2 test
  int min_spheres = 3;                    // >= 3
  int min_stereo_spheres = 1;             // >= 1, <= min_spheres
  double max_correction_mm = 30.0;        // > 0: largest distance of the given pose from P
  double max_correction_deg = 10.0;       // > 0: largest rotation of the given pose from P
  double max_position_sigma_mm = 6.5;     // > 0: largest position sigma of a detection (mm)
  bool rim_centres = true;             // locate on the rim (sphere_rim.h) where it can be followed
  double rim_sigma_per_radius = 0.03;  // >= 0: a rim-located centre's error per image radius
  bool partial_views = true;           // locate spheres cut by a border on their visible rim
  double partial_margin_radii = 0.7;   // [0.7, 1]: a cut sphere's centre this far inside, radii
  bool clipped_by_place = true;        // identify a colourless clipped LED by its place

  // Empty when valid, else the first offending field and what it needs.
  std::string validate() const;
};

struct SphereViewEvidence {
  int sphere = 0;
  bool right = false;
  bool expected = false;  // disc fully inside the view and clear of the others
  bool partial = false;   // cut by a border: used if its rim is located, else not required
  bool located = false;
  Eigen::Vector2d predicted = Eigen::Vector2d::Zero(), found = Eigen::Vector2d::Zero();
  double radius_px = 0.0, significance = 0.0, colour = 0.0;
  bool identified = false;       // colour >= min_colour and above every other class's
  double sigma_px = 0.0;         // modelled localisation error of `found`
  bool by_rim = false;           // `found` is the rim circle's centre
  bool by_chromaticity = false;  // identified by its chromaticity (darker than around it)
  bool clipped = false;          // half its inside clipped (sphere_contrast.h)
  double other_colour = 0.0;     // the largest other class's membership of its colour
  double other_claim = 0.0;      // the same of the halo, or else inside minus ring
  bool by_place = false;         // a clipped LED identified by its place (see above)
  double rim_sigma_px = 0.0;     // that fit's standard error
  double rim_radius_px = 0.0;    // and radius
};

struct VerificationResult {
  bool verified = false;
  std::string reason;  // why not verified ("" when verified)
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();  // the given pose
  bool fitted = false;  // the located centres fit one pose P (test 3 passed)
  Eigen::Isometry3d P_left_marker = Eigen::Isometry3d::Identity();  // that pose
  double chi2 = 0.0;
  int dof = 0;
  double rms_px = 0.0;                     // of the located centres at the reported pose
  Matrix6d covariance = Matrix6d::Zero();  // (translation mm, rotation rad), see above
  double position_sigma_mm = 0.0;          // sqrt of the translation block's trace
  double rotation_sigma_deg = 0.0;         // sqrt of the rotation block's largest eigenvalue
  std::vector<SphereViewEvidence> views;   // sphere-major, left then right
};

// Whether the layout tells the spheres that are not `anchored` (one flag per sphere)
// apart by their places alone: no rigid motion that keeps the anchored spheres and
// permutes the others brings every sphere within two radii of another's place (Kabsch
// alignment of the layout onto each permutation of itself).
bool layoutIdentifiesByPlace(const MarkerModel& model, const std::vector<bool>& anchored);

VerificationResult verifyMarkerPose(const StereoRig& rig, const MarkerModel& model,
                                    const Eigen::Isometry3d& T_left_marker, const cv::Mat& left_bgr,
                                    const cv::Mat& right_bgr, const VerificationOptions& options);

}  // namespace vdock
