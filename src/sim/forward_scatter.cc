#include "sim/forward_scatter.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vdock::sim {

namespace {
// Blurs `small` (reduced by `factor` from `size`) by a Gaussian of `sigma_px` (pixels
// of `size`) and returns the result at `size`. Mean preserving throughout.
void blurReduced(const cv::Mat& small, int factor, double sigma_px, cv::Size size, cv::Mat* out) {
  const double s = std::max(sigma_px / factor, 0.3);
  const int half = static_cast<int>(std::ceil(3.0 * s));
  const cv::Mat k = cv::getGaussianKernel(2 * half + 1, s, CV_32F);
  thread_local cv::Mat blurred;
  cv::sepFilter2D(small, blurred, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
  if (blurred.size() != size)
    cv::resize(blurred, *out, size, 0, 0, cv::INTER_LINEAR);
  else
    blurred.copyTo(*out);
}
}  // namespace

void forwardScatterReduced(const cv::Mat& narrow_reduced, const cv::Mat& wide_reduced,
                           int narrow_factor, int wide_factor, double sigma_narrow_px,
                           double sigma_wide_px, cv::Size size, cv::Mat* narrow_out,
                           cv::Mat* wide_out) {
  blurReduced(narrow_reduced, narrow_factor, sigma_narrow_px, size, narrow_out);
  blurReduced(wide_reduced, wide_factor, sigma_wide_px, size, wide_out);
}

void forwardScatter(const cv::Mat& narrow_src, const cv::Mat& wide_src, double sigma_narrow_px,
                    double sigma_wide_px, cv::Mat* out) {
  constexpr int kNarrow = 2, kWide = 4;
  cv::Mat n_small, w_small, n, w;
  cv::resize(narrow_src, n_small, cv::Size(narrow_src.cols / kNarrow, narrow_src.rows / kNarrow), 0,
             0, cv::INTER_AREA);
  cv::resize(wide_src, w_small, cv::Size(wide_src.cols / kWide, wide_src.rows / kWide), 0, 0,
             cv::INTER_AREA);
  forwardScatterReduced(n_small, w_small, kNarrow, kWide, sigma_narrow_px, sigma_wide_px,
                        narrow_src.size(), &n, &w);
  cv::add(n, w, *out);
}

}  // namespace vdock::sim
