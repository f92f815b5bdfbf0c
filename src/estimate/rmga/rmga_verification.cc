#include "estimate/rmga/rmga_verification.h"

#include <vector>

#include "estimate/rmga/pose_hypotheses.h"

namespace vdock {

std::string HypothesesOptions::validate() const {
  if (blob_candidates < 1) return "blob_candidates must be >= 1";
  return "";
}

VerificationOutcome verifyPose(const StageFrame& frame, const VerificationOptions& verification,
                               const HypothesesOptions& o, PoseState* pose) {
  // 1. The pose itself.
  std::vector<Eigen::Isometry3d> hypotheses = {pose->T};
  const VerificationResult first = verifyMarkerPose(
      frame.rig, frame.model, pose->T, *frame.frame_left, *frame.frame_right, verification);
  // 2. The other poses the images might show.
  if (o.enabled) {
    if (first.fitted) hypotheses.push_back(first.P_left_marker);
    for (const auto& c : frame.blobs.candidates(frame.left, frame.right, o.blob_candidates,
                                                frame.cores_left, frame.cores_right)) {
      if (c.spheres_used < static_cast<int>(frame.model.spheres.size())) continue;
      const RefineResult r = frame.centroid_refiner.refine(frame.left, frame.right, c.T_left_marker,
                                                           frame.frame_left, frame.frame_right);
      hypotheses.push_back(r.iterations > 0 ? r.T_left_marker : c.T_left_marker);
    }
  }
  // 3. Verified only when one pose explains the images.
  const HypothesesVerdict h =
      verifyHypotheses(frame.rig, frame.model, hypotheses, *frame.frame_left, *frame.frame_right,
                       verification, &first);
  VerificationOutcome out;
  out.verified = h.verified;
  out.reason = h.reason;
  if (h.verified) {
    if (h.chosen > 0) pose->adopt(hypotheses[h.chosen], frame.fitness);
    out.position_sigma_mm = h.result.position_sigma_mm;
    out.rotation_sigma_deg = h.result.rotation_sigma_deg;
  }
  return out;
}

}  // namespace vdock
