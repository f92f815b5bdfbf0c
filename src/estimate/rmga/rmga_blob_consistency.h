#pragma once
// Blob-consistency stage of the RM-GA: the pose checked against blob triangulation.
//
// Takes the pose so far. When blob triangulation (blob_triangulation.h) matches every
// sphere and its best pose by F lies more than disagreement_mm from the pose, that blob
// pose is refined on its rims (kept if it moved < max_refine_move_mm), fitted to the
// spheres' centres located on the frames when short of every sphere on its rims, and
// replaces the pose unless the pose rests on better evidence: good rims the blob pose's
// rims do not beat, or every sphere's located centre (unless the blob pose has every
// sphere on its rims). No blob pose: the pose is left as it was. Poses T_left_marker, mm.
// Evidence: docs/estimator.md, "Blob consistency".

#include <string>

#include "estimate/rmga/rmga_detection.h"
#include "estimate/rmga/rmga_stage.h"
#include "estimate/rmga/sphere_axis_rotation.h"

namespace vdock {

struct BlobConsistencyOptions {
  bool enabled = true;
  double disagreement_mm = 20.0;     // blob poses nearer than this (mm) agree, >= 0
  int candidates = 4;                // blob poses considered, >= 1
  double max_refine_move_mm = 50.0;  // the blob pose's rim fit is kept only when it moved
                                     // less than this (mm), > 0

  std::string validate() const;  // "" or "field must be ..." (field relative to blob_consistency.)
};

// The stage. `locate_centres`: fit the blob pose to the centres located by contrast on the
// frames (RotationOptions::contrast_search), with `contrast`'s tests. On replacement
// updates every field of *pose and carries the blob pose.
void checkBlobConsistency(const StageFrame& frame, const BlobConsistencyOptions& options,
                          const DetectionOptions& detection, bool locate_centres,
                          const AxisContrastOptions& contrast, PoseState* pose);

}  // namespace vdock
