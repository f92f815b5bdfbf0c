#pragma once
// How clearly a marker sphere stands out of the frame at a predicted place: the
// difference, in linear light, between the mean colour of its image's inside and of the
// ring of pixels around it, its colour, and its significance against the pixel noise.
//
// The label map's colour membership and the fitness read each pixel's own hue, which a
// faint sphere loses long before its light is lost: the 2 mA blue LED of seed 002's night
// currents, ~800 mm away in 35-40 FTU water, adds 0.01-0.03 (linear) to the blue channel
// of its pixels over a background of ~0.1 whose pixel noise is ~0.014, so each pixel's
// hue is mostly noise (fitness scores 0-0.26), while the mean over the ~450 pixels of its
// disc stands 16-45 noise sigmas above the ring around it. The difference of the two
// means has the sphere's colour (contrastColourMembership) because an additive veil, or a
// glow spread evenly over both, cancels in it.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "target/marker_model.h"

namespace vdock {

// How much the colour difference d (linear light, BGR) between a sphere's inside and
// its surroundings has the colour of class cls: the class's hue weight of d's hue,
// zero when d's chroma (max - min channel) is below min_saturation of its largest
// channel magnitude or the inside is not brighter in any channel. An additive veil or
// a glow spread evenly over both sides cancels in d, which the pixels' own hue (the
// label map's membership) does not: there the daylit veil of turbid water greys a
// far sphere's hue out of its window.
double contrastColourMembership(const ColorClass& cls, const Eigen::Vector3d& d_bgr);

// The class's colour as a unit vector in linear BGR: its window's centre hue at full
// saturation and value (blue 228 deg: R 0, G 0.2, B 1, normalised).
Eigen::Vector3d classColourDirection(const ColorClass& cls);

struct SphereContrast {
  Eigen::Vector3d difference_bgr = Eigen::Vector3d::Zero();  // inside minus ring, linear light
  double signal = 0.0;   // the difference along classColourDirection
  double noise = 0.0;    // standard deviation of `signal` (the ring's pixel spread)
  double colour = 0.0;   // contrastColourMembership of `evidence`
  bool clipped = false;  // half the inside clipped (a channel >= 250): its own colour is
                         // lost; the light's hue survives in the halo, the ring over a
                         // background ring 2.2-2.8 radii out
  // Half the inside has two or more channels clipped: its hue is lost (a white or
  // two-primary core), and inside minus ring carries the ring's complement, not the
  // sphere's colour. With one channel clipped the inside keeps its primary's hue.
  bool hue_lost = false;
  bool has_halo = false;
  Eigen::Vector3d halo_bgr = Eigen::Vector3d::Zero();  // ring minus that background, linear
  // The colour evidence a sphere's identity is read from: of inside minus ring (unless the
  // hue is lost) and the halo (when clipped and it stands 5 noise sigmas out of the
  // background; in clear water the "halo" may be only the marker box against the water),
  // the one that carries most of the class's colour; `colour` is its membership.
  Eigen::Vector3d evidence = Eigen::Vector3d::Zero();
  // Chromaticity: the inside's colour over its channel sum minus the ring's, which keeps
  // the sphere's hue when the sphere is darker than its surroundings (a passive sphere
  // before the daylit marker box), where the difference of the means has none; its
  // component along classColourDirection and that component's noise (the ring's pixel
  // spread over the ring's channel sum).
  Eigen::Vector3d chromaticity_bgr = Eigen::Vector3d::Zero();
  double chroma_signal = 0.0, chroma_noise = 0.0;
  double chromaSignificance() const {
    return chroma_noise > 0.0 ? chroma_signal / chroma_noise : 0.0;
  }
  int inside_samples = 0, ring_samples = 0;
  double significance() const { return noise > 0.0 ? signal / noise : 0.0; }
};

// Inside: pixels within 0.7 radii of uv (clear of the rim, which blur spreads); ring:
// 1.3-1.8 radii (clear of the rim on the other side). Pixels are taken on a grid of
// max(1, radius / 10) px, so the cost stays ~500 samples whatever the radius. The
// noise of the signal is that of the difference of two means of independent pixels,
// each pixel's spread taken from the ring (which also holds any structure of the
// background there, so structure counts as noise). False when a pixel of the inside
// falls outside the image or fewer than half of the ring's pixels are in it.
bool measureSphereContrast(const cv::Mat& bgr, const Eigen::Vector2d& uv, double radius_px,
                           const ColorClass& cls, SphereContrast* out);

// The place near uv0 (within reach_px) where the sphere stands out most: the largest
// signal of measureSphereContrast on a grid of a third of the radius, then in 3 x 3
// neighbourhoods at half the step down to 1 px, and a parabola through the best and its
// neighbours in each direction. False when no place
// could be measured.
bool locateSphereByContrast(const cv::Mat& bgr, const Eigen::Vector2d& uv0, double radius_px,
                            const ColorClass& cls, double reach_px, Eigen::Vector2d* uv,
                            SphereContrast* contrast);

}  // namespace vdock
