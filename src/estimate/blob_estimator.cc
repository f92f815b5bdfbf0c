#include "estimate/blob_estimator.h"

#include <chrono>

#include "core/error.h"

namespace vdock {

BlobEstimator::BlobEstimator(const StereoRig& rig, const MarkerModel& model, double threshold,
                             const LabelMapOptions& labels, const BlobTriangulationOptions& options)
    : classifier_(model.colors),
      fitness_(rig, model),
      blobs_(rig, model, options),
      label_options_(labels),
      threshold_(threshold) {
  throwIfInvalid(labels.validate(), "estimator options", "labels.");
}

PoseEstimate BlobEstimator::estimate(const cv::Mat& left_bgr, const cv::Mat& right_bgr) {
  const auto t0 = std::chrono::steady_clock::now();
  computeLabelMap(left_bgr, classifier_, label_options_, &left_);
  computeLabelMap(right_bgr, classifier_, label_options_, &right_);
  fitness_.setFrame(&left_, &right_);
  PoseEstimate e;
  // Of the geometrically consistent candidates, report the one the images support best.
  for (const auto& c : blobs_.candidates(left_, right_, 4)) {
    if (c.spheres_used < 3) continue;  // two-sphere hypotheses are for the GA only
    const FitnessValue f = fitness_.evaluate(c.T_left_marker);
    ++e.evaluations;
    if (f.total > e.fitness || e.evaluations == 1) {
      e.T_left_marker = c.T_left_marker;
      e.fitness = f.total;
      e.fitness_hue = f.hue;
      e.fitness_brightness = f.brightness;
    }
  }
  e.detected = e.evaluations > 0 && e.fitness >= threshold_;
  e.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace vdock
