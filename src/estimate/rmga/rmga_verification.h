#pragma once
// Verification stage of the RM-GA (issue 15 section 2): a detected pose is reported
// detected only when it explains both images and no other pose does.
//
// Takes the detected pose and the frames. Verifies it (verifyMarkerPose,
// pose_verification.h) beside the hypotheses (pose_hypotheses.h): the pose fitted to the
// verification's located centres, and the blob triangulation's full-marker poses refined
// on their rims. Returns verified or not with the reason and, when verified, the
// uncertainty (position_sigma_mm in mm, rotation_sigma_deg in degrees); adopts the chosen
// hypothesis when it is not the pose itself. Evidence: docs/estimator.md, "Verification".

#include <limits>
#include <string>

#include "estimate/rmga/pose_verification.h"
#include "estimate/rmga/rmga_stage.h"

namespace vdock {

struct HypothesesOptions {
  bool enabled = true;      // verify the hypotheses beside the pose
  int blob_candidates = 4;  // blob-triangulation poses considered, >= 1

  std::string validate() const;  // "" or "field must be ..." (field relative to hypotheses.)
};

struct VerificationOutcome {
  bool verified = false;
  std::string reason;  // why not verified ("" when verified)
  double position_sigma_mm = std::numeric_limits<double>::quiet_NaN();  // when verified
  double rotation_sigma_deg = std::numeric_limits<double>::quiet_NaN();
};

// Requires frame.hasFrames().
VerificationOutcome verifyPose(const StageFrame& frame, const VerificationOptions& verification,
                               const HypothesesOptions& hypotheses, PoseState* pose);

}  // namespace vdock
