#include "estimate/rmga/rmga_estimator.h"

#include <algorithm>
#include <cmath>

namespace vdock {

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

RmgaEstimator::RmgaEstimator(const StereoRig& rig, const MarkerModel& model,
                             const RmgaOptions& options)
    : rig_(rig),
      model_(model),
      options_(options),
      coding_(options.search_box),
      classifier_(model.colors),
      fitness_(rig, model),
      refiner_(rig, model, options.refinement),
      centroid_refiner_(rig, model),
      blobs_(rig, model, options.blobs),
      ga_(options.ga, options.seed) {}

void RmgaEstimator::reset() {
  ga_ = GeneticSearch(options_.ga, options_.seed);
  frames_lost_ = 0;
  cold_ = true;
  have_last_ = false;
  have_velocity_ = false;
  last_fitness_ = 0.0;
}

cv::Rect RmgaEstimator::regionOfInterest(const PinholeCamera& cam,
                                         const Eigen::Isometry3d& T) const {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& s : model_.spheres) {
    const Eigen::Vector3d c = T * s.center_mm;
    if (c.z() <= 2.0 * s.radius_mm) return {0, 0, cam.width(), cam.height()};
    const Eigen::Vector2d uv = cam.project(c);
    const double r = 1.6 * cam.fx() * s.radius_mm / c.z() + options_.roi_margin_px;
    x0 = std::min(x0, uv.x() - r);
    y0 = std::min(y0, uv.y() - r);
    x1 = std::max(x1, uv.x() + r);
    y1 = std::max(y1, uv.y() + r);
  }
  const cv::Rect box(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)),
                     static_cast<int>(std::ceil(x1 - x0)) + 1,
                     static_cast<int>(std::ceil(y1 - y0)) + 1);
  return box & cv::Rect(0, 0, cam.width(), cam.height());
}

double RmgaEstimator::geneFitness(const Gene& g) const {
  Eigen::Isometry3d T;
  if (!coding_.decode(g, &T)) return -1.0;
  return fitness_.evaluate(T).total;
}

void RmgaEstimator::smartSeed(const LabelMap& left, const LabelMap& right) {
  const auto candidates = blobs_.candidates(left, right, 6);
  std::vector<Gene> genes;
  for (const auto& c : candidates) genes.push_back(coding_.encode(c.T_left_marker));
  ga_.inject(genes);
}

void RmgaEstimator::predictCameraMotion(const Eigen::Isometry3d& T_new_old) {
  ga_.transform([&](const Gene& g) {
    Eigen::Isometry3d T;
    if (!coding_.decode(g, &T)) return g;
    return coding_.encode(T_new_old * T);
  });
}

PoseEstimate RmgaEstimator::missingFrame() {
  PoseEstimate e;
  const auto& best = ga_.best();
  coding_.decode(best.gene, &e.T_left_marker);
  ++frames_lost_;
  have_last_ = false;
  have_velocity_ = false;
  last_fitness_ = 0.0;
  return e;
}

PoseEstimate RmgaEstimator::estimate(const cv::Mat& left_bgr, const cv::Mat& right_bgr) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options_.predict_motion && have_last_ && have_velocity_) {
    predictCameraMotion(velocity_);
    last_T_ = velocity_ * last_T_;
  }
  const bool tracked = options_.roi_tracking && have_last_;
  if (tracked) {
    const cv::Rect roi_left = regionOfInterest(rig_.left, last_T_);
    const cv::Rect roi_right = regionOfInterest(rig_.right, rig_.T_right_left * last_T_);
    computeLabelMap(left_bgr, classifier_, options_.labels, &left_labels_, &roi_left);
    computeLabelMap(right_bgr, classifier_, options_.labels, &right_labels_, &roi_right);
  } else {
    computeLabelMap(left_bgr, classifier_, options_.labels, &left_labels_);
    computeLabelMap(right_bgr, classifier_, options_.labels, &right_labels_);
  }
  const double label_ms = msSince(t0);
  const double fitness_before = last_fitness_;
  frame_left_ = &left_bgr;
  frame_right_ = &right_bgr;
  PoseEstimate e = estimateFromLabels(left_labels_, right_labels_);
  e.time_ms += label_ms;
  if (tracked && e.fitness < options_.reacquire_below_fraction * fitness_before) {
    // The fitness fell sharply: the marker may have left the region of interest or the
    // population (a jump), and a stale pose can still pass the threshold. Search the
    // whole frame again as if lost (blob seeds, more immigrants), from the population.
    const auto t1 = std::chrono::steady_clock::now();
    computeLabelMap(left_bgr, classifier_, options_.labels, &left_labels_);
    computeLabelMap(right_bgr, classifier_, options_.labels, &right_labels_);
    have_last_ = false;
    have_velocity_ = false;
    frames_lost_ = std::max(frames_lost_, 1);
    const double first_ms = e.time_ms;
    e = estimateFromLabels(left_labels_, right_labels_);
    e.time_ms = first_ms + msSince(t1);
  }
  frame_left_ = frame_right_ = nullptr;
  return e;
}

PoseEstimate RmgaEstimator::estimateFromLabels(const LabelMap& left, const LabelMap& right) {
  const auto t0 = std::chrono::steady_clock::now();
  fitness_.setFrame(&left, &right);
  const bool lost = cold_ || frames_lost_ > 0;
  if (frames_lost_ >= options_.restart_after_lost_frames) {
    ga_.randomize();
    frames_lost_ = 0;
  }
  if (options_.smart_start && (lost || last_fitness_ < options_.reseed_below_fitness))
    smartSeed(left, right);
  cold_ = false;

  const auto fit = [this](const Gene& g) { return geneFitness(g); };
  PoseEstimate e;
  e.evaluations = ga_.evaluateAll(fit);
  const int immigrants = static_cast<int>(std::lround(
      (lost ? options_.immigrants_lost : options_.immigrants_tracking) * options_.ga.population));
  for (;;) {
    if (options_.budget_ms > 0) {
      if (e.generations > 0 && msSince(t0) >= options_.budget_ms) break;
    } else if (e.generations >= options_.generations) {
      break;
    }
    e.evaluations += ga_.step(fit, immigrants);
    ++e.generations;
  }

  Eigen::Isometry3d T;
  coding_.decode(ga_.best().gene, &T);
  FitnessValue f = fitness_.evaluate(T);
  e.fitness_before_refine = f.total;
  if (options_.refine && f.total > 0.05) {
    RefineResult r;
    bool on_rims = false;
    if (options_.refinement_method == RmgaOptions::Refinement::kCentroid) {
      r = centroid_refiner_.refine(left, right, T, frame_left_, frame_right_);
      on_rims = r.iterations > 0;
    }
    // The silhouette refiner also serves when too few clean centroids could be measured
    // (a sphere touching clutter of its colour, or leaving the image).
    if (r.iterations == 0) {
      std::vector<double> hue, bright;
      fitness_.sphereScores(T, &hue, &bright);
      r = refiner_.refine(left, right, T, hue, bright);
    }
    const FitnessValue fr = fitness_.evaluate(r.T_left_marker);
    // The refined pose is kept unless the (nearest-pixel) fitness says it is clearly
    // worse, which happens only when the refinement slid off onto clutter. The rim
    // fit checks each rim point itself, and in turbid water the fitness is itself
    // biased (it scores the glow-dilated colour blobs: higher a few mm too close than
    // at the truth), so it is allowed a larger drop there.
    const double max_drop = on_rims ? 0.15 : 0.05;
    if (r.iterations > 0 && fr.total >= f.total - max_drop &&
        (r.T_left_marker.translation() - T.translation()).norm() < 50.0) {
      T = r.T_left_marker;
      f = fr;
      e.refined = true;
      e.covariance = r.covariance;
      ga_.inject({coding_.encode(T)});
    }
  }
  e.T_left_marker = T;
  e.fitness = f.total;
  e.fitness_hue = f.hue;
  e.fitness_brightness = f.brightness;
  e.detected = f.total >= options_.threshold;
  frames_lost_ = e.detected ? 0 : frames_lost_ + 1;
  // The motion since the last detection, kept only across consecutive detections.
  // (last_T_ already holds the prediction when one was applied; compare with the
  // estimate of the previous frame, which is velocity_^-1 * last_T_ then.)
  if (e.detected && have_last_) {
    const Eigen::Isometry3d previous =
        (options_.predict_motion && have_velocity_) ? velocity_.inverse() * last_T_ : last_T_;
    velocity_ = T * previous.inverse();
    have_velocity_ = true;
  } else {
    have_velocity_ = false;
  }
  have_last_ = e.detected;
  last_T_ = T;
  last_fitness_ = e.detected ? f.total : 0.0;
  e.time_ms = msSince(t0);
  return e;
}

}  // namespace vdock
