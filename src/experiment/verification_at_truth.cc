#include "experiment/verification_at_truth.h"

#include <algorithm>
#include <cmath>

#include "experiment/accuracy_sweep.h"

namespace vdock::experiment {

std::vector<TruthVerificationFrame> verifyAtTruth(const std::vector<StereoImageSet>& sets,
                                                  const VerificationOptions& options) {
  std::vector<TruthVerificationFrame> out;
  for (const StereoImageSet& set : sets)
    for (const StereoSetFrame& f : set.frames) {
      const cv::Mat left = readSetImage(f.left, set.rig.left);
      const cv::Mat right = readSetImage(f.right, set.rig.right);
      TruthVerificationFrame t;
      t.set = set.name;
      t.id = f.id;
      t.lighting = f.lighting;
      t.ftu = f.ftu;
      t.leds = f.leds;
      t.result = verifyMarkerPose(set.rig, set.marker, f.T_left_marker, left, right, options);
      out.push_back(std::move(t));
    }
  return out;
}

TruthVerificationSummary summariseTruthVerification(
    const std::vector<TruthVerificationFrame>& frames) {
  TruthVerificationSummary s;
  std::vector<double> radii, normalised;
  for (const auto& f : frames) {
    ++s.frames;
    s.verified += f.result.verified;
    for (const SphereViewEvidence& v : f.result.views) {
      if (!v.located) continue;
      ++s.located;
      const double d = (v.found - v.predicted).norm();
      radii.push_back(d / v.radius_px);
      normalised.push_back(d / v.sigma_px);
    }
  }
  s.offset_radii_median = quantile(radii, 0.5);
  s.offset_radii_p90 = quantile(radii, 0.9);
  s.normalised_median = quantile(normalised, 0.5);
  s.normalised_p95 = quantile(normalised, 0.95);
  return s;
}

}  // namespace vdock::experiment
