#include "sim/forward_scatter.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vdock::sim {

namespace {
// Blurs `src` by a Gaussian of `sigma_px` (pixels of src) after reducing it by
// `factor`, and returns the result at src's resolution. Mean preserving throughout.
void reducedBlur(const cv::Mat& src, int factor, double sigma_px, cv::Mat* out) {
  cv::Mat small;
  if (factor > 1)
    cv::resize(src, small, cv::Size(src.cols / factor, src.rows / factor), 0, 0, cv::INTER_AREA);
  else
    small = src;
  const double s = std::max(sigma_px / factor, 0.3);
  const int half = static_cast<int>(std::ceil(3.0 * s));
  const cv::Mat k = cv::getGaussianKernel(2 * half + 1, s, CV_32F);
  cv::Mat blurred;
  cv::sepFilter2D(small, blurred, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
  if (factor > 1)
    cv::resize(blurred, *out, src.size(), 0, 0, cv::INTER_LINEAR);
  else
    *out = blurred;
}
}  // namespace

void forwardScatter(const cv::Mat& narrow_src, const cv::Mat& wide_src, double sigma_narrow_px,
                    double sigma_wide_px, cv::Mat* out) {
  cv::Mat n, w;
  reducedBlur(narrow_src, 2, sigma_narrow_px, &n);
  reducedBlur(wide_src, 4, sigma_wide_px, &w);
  cv::add(n, w, *out);
}

}  // namespace vdock::sim
