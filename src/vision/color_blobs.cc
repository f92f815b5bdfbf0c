#include "vision/color_blobs.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vdock {

std::vector<ColorBlob> findColorBlobs(const LabelMap& map, int channel,
                                      const BlobOptions& options) {
  // Components are found on a half-resolution mask (a cell is set when any of its 2x2
  // pixels is), four times fewer pixels for connectedComponents; centroid, area and
  // mass are then measured at full resolution inside each component's box.
  const cv::Rect valid = map.valid & cv::Rect(0, 0, map.width, map.height);
  const int hw = (map.width + 1) / 2, hh = (map.height + 1) / 2;
  cv::Mat mask(hh, hw, CV_8U, cv::Scalar(0));
  const uint8_t threshold = static_cast<uint8_t>(std::clamp(options.threshold, 1, 255));
  for (int y = valid.y; y < valid.y + valid.height; ++y) {
    uint8_t* m = mask.ptr<uint8_t>(y / 2);
    const uint8_t* d =
        &map.data[(static_cast<size_t>(y) * map.width + valid.x) * map.stride + channel];
    for (int x = valid.x; x < valid.x + valid.width; ++x, d += map.stride)
      m[x / 2] |= static_cast<uint8_t>(*d >= threshold);  // no branch on noisy labels
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<ColorBlob> blobs;
  for (int i = 1; i < n; ++i) {
    if (4 * stats.at<int>(i, cv::CC_STAT_AREA) < options.min_area_px) continue;
    const int x0 = 2 * stats.at<int>(i, cv::CC_STAT_LEFT),
              y0 = 2 * stats.at<int>(i, cv::CC_STAT_TOP);
    const int x1 = std::min(map.width, x0 + 2 * stats.at<int>(i, cv::CC_STAT_WIDTH));
    const int y1 = std::min(map.height, y0 + 2 * stats.at<int>(i, cv::CC_STAT_HEIGHT));
    double sx = 0, sy = 0, sm = 0;
    int area = 0;
    for (int y = y0; y < y1; ++y) {
      const int* l = labels.ptr<int>(y / 2);
      for (int x = x0; x < x1; ++x) {
        if (l[x / 2] != i) continue;
        const uint8_t v = map.at(x, y, channel);
        if (v < threshold) continue;
        const double m = v / 255.0;
        sx += m * x;
        sy += m * y;
        sm += m;
        ++area;
      }
    }
    if (sm <= 0 || area < options.min_area_px) continue;
    ColorBlob b;
    b.center_px = {sx / sm, sy / sm};
    b.area_px = area;
    b.radius_px = std::sqrt(area / M_PI);
    b.mass = sm;
    blobs.push_back(b);
  }
  std::sort(blobs.begin(), blobs.end(),
            [](const ColorBlob& a, const ColorBlob& b) { return a.mass > b.mass; });
  if (static_cast<int>(blobs.size()) > options.max_blobs) blobs.resize(options.max_blobs);
  return blobs;
}

}  // namespace vdock
