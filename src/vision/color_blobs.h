#pragma once
// Connected regions of one colour class in a label map: the "2D" features of the
// blob-triangulation baseline and of the RM-GA's smart start.

#include <vector>

#include <Eigen/Core>

#include "vision/label_map.h"

namespace vdock {

struct ColorBlob {
  Eigen::Vector2d center_px;  // membership-weighted centroid
  double area_px = 0;         // pixels at or above the threshold
  double radius_px = 0;       // sqrt(area / pi)
  double mass = 0;            // sum of memberships (0..1 each)
};

struct BlobOptions {
  int threshold = 110;  // membership (0..255) a pixel needs to belong to a blob
  double min_area_px = 6.0;
  int max_blobs = 4;  // per colour and image, largest first
};

// Blobs of `channel`, largest mass first.
std::vector<ColorBlob> findColorBlobs(const LabelMap& map, int channel,
                                      const BlobOptions& options = {});

// findColorBlobs at each of `thresholds` (options.threshold is not used), the same blobs
// for less work: the masks are built in one pass over the label map.
std::vector<std::vector<ColorBlob>> findColorBlobsAtThresholds(const LabelMap& map, int channel,
                                                               const std::vector<int>& thresholds,
                                                               const BlobOptions& options = {});

}  // namespace vdock
