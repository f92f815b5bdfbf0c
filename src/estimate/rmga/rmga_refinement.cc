#include "estimate/rmga/rmga_refinement.h"

#include <limits>

namespace vdock {

std::string RefinementOptions::validate() const {
  if (!(min_fitness >= 0 && min_fitness <= 1)) return "min_fitness must be in [0, 1]";
  if (!(max_drop_confirmed >= 0 && max_drop_confirmed <= 1))
    return "max_drop_confirmed must be in [0, 1]";
  if (!(max_drop_rims >= 0 && max_drop_rims <= 1)) return "max_drop_rims must be in [0, 1]";
  if (!(max_drop_silhouette >= 0 && max_drop_silhouette <= 1))
    return "max_drop_silhouette must be in [0, 1]";
  if (!(max_move_mm > 0)) return "max_move_mm must be > 0";
  if (silhouette.max_iterations < 1) return "silhouette.max_iterations must be >= 1";
  return "";
}

bool keepRefinedPose(const RefinementOptions& o, const DetectionOptions& detection,
                     const Eigen::Isometry3d& T, double f_before, const RefineResult& r,
                     bool on_rims, double f_after, bool* confirmed) {
  const bool rims_good = on_rims && rimsConfirm(detection, r.sphere_views, r.rms_px, f_after);
  const double max_drop = rims_good ? o.max_drop_confirmed
                          : on_rims ? o.max_drop_rims
                                    : o.max_drop_silhouette;
  const double max_move_mm = rims_good ? std::numeric_limits<double>::infinity() : o.max_move_mm;
  if (confirmed) *confirmed = rims_good;
  return r.iterations > 0 && f_after >= f_before - max_drop &&
         (r.T_left_marker.translation() - T.translation()).norm() < max_move_mm;
}

RefinementOutcome refinePose(const StageFrame& frame, const RefinementOptions& o,
                             const DetectionOptions& detection, PoseState* pose) {
  RefinementOutcome out;
  if (!o.enabled || !(pose->f.total > o.min_fitness)) return out;
  // 1. The rim fit, with the frames' rim profiles where there are frames.
  RefineResult r;
  bool on_rims = false;
  if (o.method == RefinementOptions::Method::kCentroid) {
    r = frame.centroid_refiner.refine(frame.left, frame.right, pose->T, frame.frame_left,
                                      frame.frame_right);
    on_rims = r.iterations > 0;
  }
  // 2. The silhouette refiner where the rim fit had too few clean views (or by choice).
  if (r.iterations == 0) {
    std::vector<double> hue, bright;
    frame.fitness.sphereScores(pose->T, &hue, &bright);
    r = frame.silhouette_refiner.refine(frame.left, frame.right, pose->T, hue, bright);
  }
  // 3. Keep or drop.
  const FitnessValue fr = frame.fitness.evaluate(r.T_left_marker);
  bool confirmed = false;
  if (!keepRefinedPose(o, detection, pose->T, pose->f.total, r, on_rims, fr.total, &confirmed))
    return out;
  pose->on_good_rims = confirmed;
  pose->T = r.T_left_marker;
  pose->f = fr;
  pose->rim_views = r.sphere_views;
  pose->rim_rms_px = r.rms_px;
  pose->carried.push_back(pose->T);
  out.refined = true;
  out.covariance = r.covariance;
  return out;
}

}  // namespace vdock
