#pragma once
// Local refinement of a marker pose on soft label maps, beyond the seeds.
//
// The GA works on a 12-bit grid with nearest-pixel samples, which caps its accuracy
// at about a pixel. The refiner polishes its best pose by Levenberg-Marquardt on
// bilinearly sampled label maps: for each sphere, view and informative channel, sample
// points are laid on the sphere's exact silhouette geometry (the circle where the
// viewing cone touches the sphere: centre c (1 - r^2/d^2), radius r sqrt(d^2 - r^2)/d,
// in the plane normal to c), at fractions 0.55, 0.7, 0.82, 0.92 inside and 1.08, 1.18,
// 1.3, 1.45 outside, 12 angles each, projected through the full camera model. Residuals
// are (membership - 1) inside and (membership - 0) outside, so the optimum centres
// every silhouette on its colour blob in both images at sub-pixel precision.
//
// The silhouettes' apparent size is a free parameter (one scale shared by all spheres,
// within +-40 %): glow, blur, the camera's response and the colour thresholds all
// change how large a sphere looks, while its centre in each image is unaffected, so
// depth comes from the stereo disparity of the centres and not from a size that other
// renderers and real cameras get wrong.
//
// A channel of a sphere-view takes part only when its GA score is at least
// min_channel_score: a sphere hidden in one view, or a brightness map with nothing
// bright in it, does not drag the pose.
//
// Jacobian: the pattern moves with its sphere centre c_L (left frame), so for a
// perturbation delta = (rho, phi) applied on the left (see perturbLeft),
// d r / d delta = grad m(uv) * d uv / d p * d p / d delta, with d p / d delta =
// [I, -[c_L]x] for the left view and R_right_left [I, -[c_L]x] for the right. It ignores
// the change of the pattern's shape with the pose, which Gauss-Newton tolerates; each
// step is accepted on the true cost.

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "camera/stereo_rig.h"
#include "estimate/pose_estimate.h"
#include "geometry/se3.h"
#include "target/marker_model.h"
#include "vision/label_map.h"

namespace vdock {

struct RefineOptions {
  int max_iterations = 20;
  double min_channel_score = 0.15;
  // Brightness takes part only where it clearly marks the sphere (LEDs in the dark).
  double min_brightness_score = 0.35;
  double min_step_mm = 1e-3;  // converged when the step is below this (and 1e-5 rad)
};

struct RefineResult {
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();
  bool converged = false;
  int iterations = 0;
  int residuals = 0;
  double cost_before = 0.0;
  double cost_after = 0.0;
  double silhouette_scale = 1.0;  // apparent/model silhouette size at the optimum
  // Views (0-2) in which each sphere's rim was measured in the final round (the rim
  // fit only; empty for the silhouette refiner).
  std::vector<int> sphere_views;
  double rms_px = 0.0;  // rms rim residual at the optimum (the rim fit only)
  std::optional<Matrix6d> covariance;
};

class PoseRefiner {
 public:
  PoseRefiner(const StereoRig& rig, const MarkerModel& model, const RefineOptions& options = {});

  // hue_scores / brightness_scores: per sphere-view scores at T_init, left views first
  // (MarkerFitness::sphereScores), which select the channels that take part.
  RefineResult refine(const LabelMap& left, const LabelMap& right, const Eigen::Isometry3d& T_init,
                      const std::vector<double>& hue_scores,
                      const std::vector<double>& brightness_scores) const;

 private:
  struct Term {
    int sphere;
    bool right;
    int channel;
  };
  // Cost (sum of squared residuals) at T; with H and g non-null, also J^T J and J^T r.
  using Matrix7d = Eigen::Matrix<double, 7, 7>;
  using Vector7d = Eigen::Matrix<double, 7, 1>;
  double accumulate(const LabelMap& left, const LabelMap& right, const std::vector<Term>& terms,
                    const Eigen::Isometry3d& T, double log_scale, Matrix7d* H, Vector7d* g,
                    int* count) const;

  StereoRig rig_;
  MarkerModel model_;
  RefineOptions options_;
  std::vector<double> ring_rho_;
  std::vector<double> ring_target_;
  int angles_ = 12;
};

}  // namespace vdock
