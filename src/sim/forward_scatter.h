#pragma once
// Forward scatter of the direct signal as a blur (Jaffe-McGlamery): the light that
// reached the camera after narrow-angle scattering (N) spread by a Gaussian of
// angular width sigma_n, and after wide-angle scattering (W, the glow halo around the
// LED spheres) by a Gaussian of width sigma_w. Both kernels are normalised (sum 1)
// and images are extended by reflection at the border, so the scattered energy is
// conserved (a uniform field stays uniform; a source inside the image keeps its total).
//
// The blurs run at reduced resolution (narrow at 1/2 of the input, wide at 1/4),
// which the kernels' widths (about 4 px and 30 px at full resolution) allow.

#include <opencv2/core.hpp>

namespace vdock::sim {

// narrow_src, wide_src: CV_32FC3 images at the same resolution (the renderer's half
// resolution). sigma_*_px: kernel widths in pixels of that resolution. Writes the
// scattered light at that resolution into *out (allocated as needed).
void forwardScatter(const cv::Mat& narrow_src, const cv::Mat& wide_src, double sigma_narrow_px,
                    double sigma_wide_px, cv::Mat* out);

}  // namespace vdock::sim
