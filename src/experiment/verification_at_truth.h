#pragma once
// The verification stage (pose_verification.h) given the TRUE pose of every frame of
// image sets that vdock did not render (stereo_image_set.h): how often it refuses a
// right pose, and why, and how far its located centres lie from where the truth puts
// the spheres, in radii and in their modelled sigmas. The evidence behind the
// verification's centre-error model, on any image source. Only this experiment reads
// the truth.

#include <string>
#include <vector>

#include "estimate/rmga/pose_verification.h"
#include "experiment/stereo_image_set.h"

namespace vdock::experiment {

struct TruthVerificationFrame {
  std::string set, id, lighting;
  double ftu = 0;
  bool leds = false;
  VerificationResult result;  // at the true pose
};

struct TruthVerificationSummary {
  int frames = 0, verified = 0;
  int located = 0;  // views located
  // Of the located views: |found - truth's image centre| over the image radius, and
  // over the modelled sigma (a 2-D Gaussian's median is 1.18, p95 2.45).
  double offset_radii_median = 0, offset_radii_p90 = 0;
  double normalised_median = 0, normalised_p95 = 0;
};

// Throws InputError when an image cannot be read or differs from the calibration's size.
std::vector<TruthVerificationFrame> verifyAtTruth(const std::vector<StereoImageSet>& sets,
                                                  const VerificationOptions& options);

TruthVerificationSummary summariseTruthVerification(
    const std::vector<TruthVerificationFrame>& frames);

}  // namespace vdock::experiment
