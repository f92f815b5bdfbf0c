#pragma once
// Domain randomisation of vdock's RGB-D connector renders, for training the learned
// detector only (`vdock train-detector`); the experiments render the default look.
// randomConnectorAppearance (rim, bore, slot, wall and tank-face finishes), randomLighting
// (the point light's direction, distance and level; ambient) and applyRandomImageEffects
// (white balance, exposure, gamma, blur, offsets, noise, cut-outs, a tool bar) on the 8-bit
// BGR frame. Every draw comes from the caller's std::mt19937_64: same generator state, same
// result. The ranges of every draw: docs/simulator.md, "sim/rgbd_randomization.h".

#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim/rgbd_renderer.h"
#include "target/connector_model.h"

namespace vdock {

// A random look for `model` (marks are kept off the connector).
ConnectorAppearance randomConnectorAppearance(std::mt19937_64& rng, const ConnectorModel& model);

// A random light for a connector whose centre is at connector_camera_mm (camera frame).
Lighting randomLighting(std::mt19937_64& rng, const Eigen::Vector3d& connector_camera_mm);

// The frame with random sensor and clutter effects; center_px and rim_radius_px place the
// tool bar (rim_radius_px <= 0: no bar). Returns a new CV_8UC3 image.
cv::Mat applyRandomImageEffects(const cv::Mat& bgr, const Eigen::Vector2d& center_px,
                                double rim_radius_px, std::mt19937_64& rng);

}  // namespace vdock
