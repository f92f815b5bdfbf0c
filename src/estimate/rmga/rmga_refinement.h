#pragma once
// Refinement stage of the RM-GA: the GA's pose polished on the images, then kept or dropped.
//
// Takes the search's pose (PoseState::T, F) and refines it by the rim fit
// (CentroidRefiner: each sphere's rim fitted to its image conic, centroid_refiner.h) or by
// Levenberg-Marquardt on label samples (PoseRefiner, pose_refiner.h), the latter also when
// the rim fit has too few clean views. The refined pose is kept (keepRefinedPose) unless F
// drops by more than the allowed amount or the pose moved max_move_mm or more; a rim fit
// that confirms a detection by itself is trusted however far it moved. On failure (no
// refiner converged, or dropped) the pose is left as it was. Evidence: docs/estimator.md,
// "Refinement".

#include <optional>
#include <string>

#include "estimate/rmga/pose_refiner.h"
#include "estimate/rmga/rmga_detection.h"
#include "estimate/rmga/rmga_stage.h"

namespace vdock {

struct RefinementOptions {
  bool enabled = true;  // refine the GA's pose at all
  // centroid: the rim fit (default); silhouette: Levenberg-Marquardt on label samples.
  enum class Method { kCentroid, kSilhouette } method = Method::kCentroid;
  RefineOptions silhouette;           // the silhouette refiner's own options (pose_refiner.h)
  double min_fitness = 0.05;          // refine only a GA pose whose F exceeds this, [0, 1]
  double max_drop_confirmed = 1.0;    // F drop allowed for a rim fit that confirms, [0, 1]
  double max_drop_rims = 0.15;        // F drop allowed for another rim fit, [0, 1]
  double max_drop_silhouette = 0.05;  // F drop allowed for the silhouette refiner, [0, 1]
  double max_move_mm = 50.0;          // a move this far (mm) is a slide onto clutter, > 0
                                      // (not applied to a rim fit that confirms)

  std::string validate() const;  // "" or "field must be ..." (field relative to refinement.)
};

// The keep-or-drop rule: whether refinement `r` (on_rims: by the rim fit) from pose T at
// fitness f_before, reaching fitness f_after, is kept. *confirmed (optional) says whether
// it is a rim fit that confirms a detection by itself.
bool keepRefinedPose(const RefinementOptions& options, const DetectionOptions& detection,
                     const Eigen::Isometry3d& T, double f_before, const RefineResult& r,
                     bool on_rims, double f_after, bool* confirmed = nullptr);

struct RefinementOutcome {
  bool refined = false;                // the refined pose was kept
  std::optional<Matrix6d> covariance;  // the refiner's covariance of the kept pose
};

// Refines pose->T; when kept, updates T, F, the rim views and rms, on_good_rims, and
// carries the pose.
RefinementOutcome refinePose(const StageFrame& frame, const RefinementOptions& options,
                             const DetectionOptions& detection, PoseState* pose);

}  // namespace vdock
