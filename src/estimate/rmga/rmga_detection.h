#pragma once
// Detection decision of the RM-GA: whether the settled pose is reported detected (before
// verification, rmga_verification.h). Detected when at least two spheres are seen and
// F >= threshold, or a rim fit confirms the pose (enough spheres measured on both rims,
// small rms, F not negligible), or every sphere was located on the frames and the pose
// fits those centres within the rim confirmation's residual. Otherwise not detected, with
// the reason. Evidence for the knobs: docs/estimator.md, "Detection".

#include <string>
#include <vector>

#include "estimate/rmga/rmga_stage.h"

namespace vdock {

struct DetectionOptions {
  double threshold = 0.4;                 // detected when F >= this, [0, 1]
  double rim_confirm_rms_px = 2.0;        // rim or located-centre fits with an rms <= this (px)
                                          // confirm a detection, >= 0 (0: off)
  double rim_confirm_min_fitness = 0.15;  // a rim fit confirms only with F >= this, [0, 1]
  int rim_confirm_min_spheres = 2;        // ... and this many spheres on both rims, >= 2

  std::string validate() const;  // "" or "field must be ..." (field relative to detection.)
};

// Whether a rim fit (views per sphere, rms px) at fitness F confirms a detection by itself.
bool rimsConfirm(const DetectionOptions& options, const std::vector<int>& views, double rms_px,
                 double fitness);

struct DetectionDecision {
  bool detected = false;
  std::string reason;  // why not detected ("" when detected)
};

DetectionDecision decideDetection(const DetectionOptions& options, const PoseState& pose);

}  // namespace vdock
