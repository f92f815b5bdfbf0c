#include "estimate/rmga/rmga_blob_consistency.h"

namespace vdock {

std::string BlobConsistencyOptions::validate() const {
  if (!(disagreement_mm >= 0)) return "disagreement_mm must be >= 0";
  if (candidates < 1) return "candidates must be >= 1";
  if (!(max_refine_move_mm > 0)) return "max_refine_move_mm must be > 0";
  return "";
}

namespace {
// The blob-triangulation pose matching every sphere with the best F (false: none).
bool bestFullBlobPose(const StageFrame& frame, int candidates, Eigen::Isometry3d* T_blob) {
  double best_f = -1.0;
  for (const auto& c : frame.blobs.candidates(frame.left, frame.right, candidates, frame.cores_left,
                                              frame.cores_right)) {
    if (c.spheres_used < static_cast<int>(frame.model.spheres.size())) continue;
    const double fc = frame.fitness.evaluate(c.T_left_marker).total;
    if (fc > best_f) {
      best_f = fc;
      *T_blob = c.T_left_marker;
    }
  }
  return best_f >= 0;
}
}  // namespace

void checkBlobConsistency(const StageFrame& frame, const BlobConsistencyOptions& o,
                          const DetectionOptions& detection, bool locate_centres,
                          const AxisContrastOptions& contrast, PoseState* pose) {
  if (!o.enabled) return;
  // 1. The blob pose, if it disagrees.
  Eigen::Isometry3d T_blob;
  if (!bestFullBlobPose(frame, o.candidates, &T_blob) ||
      !((T_blob.translation() - pose->T.translation()).norm() > o.disagreement_mm))
    return;
  // 2. Refined on its rims (label maps only).
  const RefineResult r = frame.centroid_refiner.refine(frame.left, frame.right, T_blob);
  const bool refined_blob =
      r.iterations > 0 &&
      (r.T_left_marker.translation() - T_blob.translation()).norm() < o.max_refine_move_mm;
  if (refined_blob) T_blob = r.T_left_marker;
  const long all_spheres = static_cast<long>(frame.model.spheres.size());
  const long blob_rims = static_cast<long>(spheresOnBothRims(r.sphere_views).size());
  // 3. Short of every sphere on its rims, fitted to the centres located on the frames.
  bool blob_located = false;
  double blob_located_rms_px = 0.0;
  if (locate_centres && frame.hasFrames() && !(refined_blob && blob_rims == all_spheres)) {
    const AxisContrastResult c = fitToLocatedSphereCentres(
        frame.rig, frame.model, T_blob, *frame.frame_left, *frame.frame_right, contrast);
    if (c.found) {
      T_blob = c.T_left_marker;
      blob_located = true;
      blob_located_rms_px = c.fit_rms_px;
    }
  }
  // 4. Replace unless the pose rests on better evidence: good rims the blob's rims do not
  // beat (more spheres on both rims, or all with a smaller rms), or located centres
  // (replaced only by a blob pose with every sphere on its rims).
  const bool blob_rims_better =
      refined_blob && (blob_rims > static_cast<long>(spheresOnBothRims(pose->rim_views).size()) ||
                       (blob_rims == all_spheres && r.rms_px < pose->rim_rms_px));
  const bool keep_located = pose->on_located_centres && !(refined_blob && blob_rims == all_spheres);
  if ((pose->on_good_rims && !blob_rims_better) || keep_located) return;
  pose->T = T_blob;
  pose->f = frame.fitness.evaluate(T_blob);
  pose->observable = true;
  pose->fully_seen = true;
  pose->rim_views = refined_blob ? r.sphere_views : std::vector<int>{};
  pose->rim_rms_px = refined_blob ? r.rms_px : 0.0;
  pose->on_good_rims = rimsConfirm(detection, pose->rim_views, pose->rim_rms_px, pose->f.total);
  pose->on_located_centres = pose->located = blob_located;
  pose->located_rms_px = blob_located_rms_px;
  pose->carried.push_back(pose->T);
}

}  // namespace vdock
