#include "estimate/rmga/pose_hypotheses.h"

#include <algorithm>
#include <sstream>

namespace vdock {

double largestSphereShiftRadii(const MarkerModel& model, const Eigen::Isometry3d& A,
                               const Eigen::Isometry3d& B) {
  double worst = 0.0;
  for (const auto& s : model.spheres)
    worst = std::max(worst, (A * s.center_mm - B * s.center_mm).norm() / s.radius_mm);
  return worst;
}

HypothesesVerdict verifyHypotheses(const StereoRig& rig, const MarkerModel& model,
                                   const std::vector<Eigen::Isometry3d>& candidates,
                                   const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                   const VerificationOptions& options,
                                   const VerificationResult* first_result) {
  HypothesesVerdict out;
  if (candidates.empty()) {
    out.reason = "no pose to verify";
    return out;
  }
  // 1. Every candidate verified on the frames; a candidate within a radius of one
  //    already verified adds nothing and is skipped.
  std::vector<VerificationResult> results(candidates.size());
  std::vector<int> verified;
  for (size_t i = 0; i < candidates.size(); ++i) {
    bool repeats = false;
    for (int k : verified)
      repeats |= largestSphereShiftRadii(model, candidates[i], candidates[k]) <= 1.0;
    if (repeats) continue;
    results[i] = i == 0 && first_result
                     ? *first_result
                     : verifyMarkerPose(rig, model, candidates[i], left_bgr, right_bgr, options);
    if (results[i].verified) verified.push_back(static_cast<int>(i));
  }
  out.verified_count = static_cast<int>(verified.size());
  if (verified.empty()) {
    out.result = results[0];
    out.reason = results[0].reason.empty() ? "not verified" : results[0].reason;
    return out;
  }
  // 2. One pose only: every verified candidate within two radii of the first.
  const int first = verified[0];
  for (int k : verified) {
    const double shift = largestSphereShiftRadii(model, candidates[first], candidates[k]);
    if (shift > 2.0) {
      std::ostringstream why;
      why.setf(std::ios::fixed);
      why.precision(1);
      why << "two poses explain the images (hypotheses " << first << " and " << k
          << " put a sphere " << shift << " radii apart)";
      out.result = results[first];
      out.reason = why.str();
      return out;
    }
  }
  out.verified = true;
  out.chosen = first;
  out.result = results[first];
  return out;
}

}  // namespace vdock
