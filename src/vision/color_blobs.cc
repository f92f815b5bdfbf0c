#include "vision/color_blobs.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vdock {

std::vector<ColorBlob> findColorBlobs(const LabelMap& map, int channel,
                                      const BlobOptions& options) {
  cv::Mat mask(map.height, map.width, CV_8U);
  for (int y = 0; y < map.height; ++y) {
    uint8_t* m = mask.ptr<uint8_t>(y);
    const uint8_t* d = &map.data[static_cast<size_t>(y) * map.width * map.stride + channel];
    for (int x = 0; x < map.width; ++x) m[x] = d[static_cast<size_t>(x) * map.stride] >= options.threshold;
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<ColorBlob> blobs;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < options.min_area_px) continue;
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    const int bw = stats.at<int>(i, cv::CC_STAT_WIDTH), bh = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    double sx = 0, sy = 0, sm = 0;
    for (int y = y0; y < y0 + bh; ++y) {
      const int* l = labels.ptr<int>(y);
      for (int x = x0; x < x0 + bw; ++x) {
        if (l[x] != i) continue;
        const double m = map.at(x, y, channel) / 255.0;
        sx += m * x;
        sy += m * y;
        sm += m;
      }
    }
    if (sm <= 0) continue;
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
