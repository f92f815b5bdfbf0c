#include "estimate/rmga/rmga_detection.h"

#include <cmath>

namespace vdock {

std::string DetectionOptions::validate() const {
  if (!(threshold >= 0 && threshold <= 1)) return "threshold must be in [0, 1]";
  if (!(rim_confirm_rms_px >= 0 && std::isfinite(rim_confirm_rms_px)))
    return "rim_confirm_rms_px must be >= 0 (0 turns it off)";
  if (!(rim_confirm_min_fitness >= 0 && rim_confirm_min_fitness <= 1))
    return "rim_confirm_min_fitness must be in [0, 1]";
  if (rim_confirm_min_spheres < 2) return "rim_confirm_min_spheres must be >= 2";
  return "";
}

bool rimsConfirm(const DetectionOptions& o, const std::vector<int>& views, double rms_px,
                 double fitness) {
  return o.rim_confirm_rms_px > 0 &&
         static_cast<long>(spheresOnBothRims(views).size()) >= o.rim_confirm_min_spheres &&
         rms_px <= o.rim_confirm_rms_px && fitness >= o.rim_confirm_min_fitness;
}

DetectionDecision decideDetection(const DetectionOptions& o, const PoseState& p) {
  const bool rims_confirm = rimsConfirm(o, p.rim_views, p.rim_rms_px, p.f.total);
  // Every sphere located in both views and fitted within the rims' residual: the evidence
  // a faint sphere's own hue lacks in the fitness.
  const bool located_confirm =
      p.located && o.rim_confirm_rms_px > 0 && p.located_rms_px <= o.rim_confirm_rms_px;
  DetectionDecision d;
  d.detected = p.observable && (p.f.total >= o.threshold || rims_confirm || located_confirm);
  if (!d.detected)
    d.reason = !p.observable
                   ? "fewer than two spheres seen: the pose is not observable"
                   : "fitness " + std::to_string(p.f.total) +
                         " below the threshold and no rim or located-centre fit confirms it";
  return d;
}

}  // namespace vdock
