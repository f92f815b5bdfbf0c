#pragma once
// A sphere's rim in a frame, along one spoke or all around: the measurement of where a
// sphere's image is that neither its background nor its light biases (the refiner's
// rim points, centroid_refiner.h, and the verification's located centres,
// pose_verification.h).
//
// Along a spoke the rim is the steepest fall of the frame's colour (sRGB decoded to
// linear light) projected on the difference between just inside and just outside the
// predicted rim, whichever is brighter: a symmetric blur (forward scatter) leaves the
// steepest point in place and an additive veil or a slowly varying glow does not move
// it, where a centroid or a contrast maximum is pulled towards the brighter side of its
// surroundings (the marker box behind a passive sphere, a LED's glow on the box).

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "target/marker_model.h"

namespace vdock {

// The rim along the spoke uv + t dir (dir a unit vector, pixels), searched for at
// t = 0.8-1.25 rim_r; *t_edge its distance from uv (px). The profile is sampled every
// 0.25 px from 0.6 to 1.45 rim_r; inside is 0.7-0.85 rim_r, outside 1.2-1.35 rim_r. With
// `colour`, the inside-outside difference must carry that class's colour
// (contrastColourMembership >= 0.5). False when the two sides differ by less than
// ~3 sRGB levels at mid-grey, no fall of 0.3 of the contrast is found, or the profile
// rises again beyond the edge (clutter, another blob).
bool rimOnImage(const cv::Mat& bgr, const Eigen::Vector2d& uv, const Eigen::Vector2d& dir,
                double rim_r, double* t_edge, const ColorClass* colour = nullptr);

struct RimCircle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // px
  double radius_px = 0.0;
  double sigma_px = 0.0;  // standard error of the centre from the rim points' scatter
  double rms_px = 0.0;    // rim points' rms distance from the circle
  int spokes = 0;         // rim points kept (of 32)
};

// The circle through a sphere's rim near uv0 (its image's predicted centre and radius,
// px): rim points on 32 spokes from the current centre (rimOnImage), a circle fitted to
// them by least squares on their distances (Gauss-Newton; points off by more than
// max(0.5 px, 3 x 1.48 MAD) dropped and the fit repeated), the spokes re-cast from the
// new centre until it moves less than 0.1 px (at most 4 rounds). Spokes that leave the
// image or, by `avoid`, end inside another sphere's disc (centre, radius px) are not
// cast. False when fewer than a quarter of the spokes give points, they leave a gap of
// more than half the outline, the fitted radius differs from radius_px by more than
// 35 %, or the centre ends more than half a radius from uv0. sigma_px: the fit's
// covariance, s^2 (J^T J)^-1 with s^2 the residuals' variance (floor 0.1 px), largest
// axis.
bool fitRimCircle(const cv::Mat& bgr, const Eigen::Vector2d& uv0, double radius_px,
                  const std::vector<std::pair<Eigen::Vector2d, double>>& avoid, RimCircle* out);

}  // namespace vdock
