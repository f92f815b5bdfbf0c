#include "estimate/rmga/rmga_estimator.h"

#include <stdexcept>

namespace vdock {

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// "" or "rmga.<prefix><message>" for a stage's validate() message.
std::string prefixed(const std::string& prefix, const std::string& message) {
  return message.empty() ? "" : "rmga." + prefix + message;
}

const RmgaOptions& validated(const RmgaOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw std::invalid_argument(why);
  return options;
}
}  // namespace

std::string RmgaOptions::validate() const {
  for (const std::string& m :
       {prefixed("search.", search.validate()), prefixed("refinement.", refinement.validate()),
        prefixed("rotation.", rotation.validate()),
        prefixed("blob_consistency.", blob_consistency.validate()),
        prefixed("detection.", detection.validate()),
        prefixed("verification.", verification.validate()),
        prefixed("hypotheses.", hypotheses.validate()), prefixed("tracking.", tracking.validate()),
        prefixed("labels.", labels.validate())})
    if (!m.empty()) return m;
  return "";
}

bool RmgaOptions::isValid(std::string* why) const {
  const std::string m = validate();
  if (why) *why = m;
  return m.empty();
}

RmgaEstimator::RmgaEstimator(const StereoRig& rig, const MarkerModel& model,
                             const RmgaOptions& options)
    : rig_(rig),
      model_(model),
      options_(validated(options)),
      coding_(options.search.box),
      classifier_(model.colors),
      fitness_(rig, model),
      refiner_(rig, model, options.refinement.silhouette),
      centroid_refiner_(rig, model),
      blobs_(rig, model, options.blobs),
      ga_(options.search.ga, options.search.seed) {}

void RmgaEstimator::reset() {
  ga_ = GeneticSearch(options_.search.ga, options_.search.seed);
  track_ = TrackState{};
}

double RmgaEstimator::geneFitness(const Gene& g) const {
  Eigen::Isometry3d T;
  if (!coding_.decode(g, &T)) return -1.0;
  return fitness_.evaluate(T).total;
}

void RmgaEstimator::predictCameraMotion(const Eigen::Isometry3d& T_new_old) {
  ga_.transform([&](const Gene& g) {
    Eigen::Isometry3d T;
    if (!coding_.decode(g, &T)) return g;
    return coding_.encode(T_new_old * T);
  });
}

void RmgaEstimator::labelFrames(const cv::Mat& left_bgr, const cv::Mat& right_bgr, bool tracked) {
  if (tracked) {
    const cv::Rect roi_left = trackingRegion(rig_.left, model_, track_.last_T, options_.tracking);
    const cv::Rect roi_right =
        trackingRegion(rig_.right, model_, rig_.T_right_left * track_.last_T, options_.tracking);
    computeLabelMap(left_bgr, classifier_, options_.labels, &left_labels_, &roi_left);
    computeLabelMap(right_bgr, classifier_, options_.labels, &right_labels_, &roi_right);
  } else {
    computeLabelMap(left_bgr, classifier_, options_.labels, &left_labels_);
    computeLabelMap(right_bgr, classifier_, options_.labels, &right_labels_);
  }
}

StageFrame RmgaEstimator::stageFrame(const LabelMap& left, const LabelMap& right) const {
  return {rig_,
          model_,
          fitness_,
          centroid_refiner_,
          refiner_,
          blobs_,
          left,
          right,
          frame_left_,
          frame_right_,
          coreFrame(frame_left_),
          coreFrame(frame_right_)};
}

std::vector<Gene> RmgaEstimator::blobSeeds(const StageFrame& frame) const {
  std::vector<Gene> genes;
  for (const auto& c :
       blobs_.candidates(frame.left, frame.right, options_.search.smart_start_candidates,
                         frame.cores_left, frame.cores_right))
    genes.push_back(coding_.encode(c.T_left_marker));
  return genes;
}

PoseState RmgaEstimator::searchedPose() const {
  PoseState pose;
  coding_.decode(ga_.best().gene, &pose.T);
  pose.f = fitness_.evaluate(pose.T);
  return pose;
}

void RmgaEstimator::writePose(const PoseState& pose, PoseEstimate* e) const {
  e->T_left_marker = pose.T;
  e->fitness = pose.f.total;
  e->fitness_hue = pose.f.hue;
  e->fitness_brightness = pose.f.brightness;
}

PoseEstimate RmgaEstimator::missingFrame() {
  PoseEstimate e;
  coding_.decode(ga_.best().gene, &e.T_left_marker);
  recordMissingFrame(&track_);
  return e;
}

PoseEstimate RmgaEstimator::estimate(const cv::Mat& left_bgr, const cv::Mat& right_bgr) {
  const auto t0 = std::chrono::steady_clock::now();
  // 1. Prediction, and the label maps (a region of interest while tracking).
  if (predictTrack(options_.tracking, &track_)) predictCameraMotion(track_.velocity);
  const bool tracked = options_.tracking.roi && track_.have_last;
  labelFrames(left_bgr, right_bgr, tracked);
  const double label_ms = msSince(t0);
  const double fitness_before = track_.last_fitness;
  frame_left_ = &left_bgr;
  frame_right_ = &right_bgr;
  // 2. The stages.
  PoseEstimate e = estimateFromLabels(left_labels_, right_labels_);
  e.time_ms += label_ms;
  // 3. Re-acquisition: the fitness fell sharply (a jump out of the region or the
  // population, or a stale pose): the whole frame again as if lost.
  if (shouldReacquire(options_.tracking, tracked, e.fitness, fitness_before)) {
    const auto t1 = std::chrono::steady_clock::now();
    labelFrames(left_bgr, right_bgr, false);
    markReacquiring(&track_);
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
  const StageFrame frame = stageFrame(left, right);
  PoseEstimate e;

  // 1. Search: the carried population on this frame's label maps.
  const SearchOutcome search = searchFrame(
      options_.search, track_.lost(), track_.last_fitness, &track_.frames_lost, &ga_,
      [this](const Gene& g) { return geneFitness(g); }, [&] { return blobSeeds(frame); }, t0);
  track_.cold = false;
  e.generations = search.generations;
  e.evaluations = search.evaluations;
  PoseState pose = searchedPose();
  e.fitness_before_refine = pose.f.total;

  // 2. Refinement on the spheres' rims (or silhouettes).
  const RefinementOutcome refined =
      refinePose(frame, options_.refinement, options_.detection, &pose);
  e.refined = refined.refined;
  e.covariance = refined.covariance;

  // 3. The rotation two spheres leave open; 4. blob consistency.
  resolveUnobservableRotation(frame, options_.rotation, track_.rotationPrior(), &pose);
  checkBlobConsistency(frame, options_.blob_consistency, options_.detection,
                       options_.rotation.contrast_search, options_.rotation.contrast, &pose);

  // 5. Detected by the fitness or a confirming fit; 6. verified on the frames.
  const DetectionDecision decision = decideDetection(options_.detection, pose);
  e.detected = decision.detected;
  e.reason = decision.reason;
  if (e.detected && options_.verify && frame.hasFrames()) {
    const VerificationOutcome v =
        verifyPose(frame, options_.verification, options_.hypotheses, &pose);
    e.detected = v.verified;
    e.reason = v.reason;
    e.position_sigma_mm = v.position_sigma_mm;
    e.rotation_sigma_deg = v.rotation_sigma_deg;
  }
  writePose(pose, &e);

  // 7. Carried to the next frame: the poses settled on, and the track.
  for (const Eigen::Isometry3d& P : pose.carried) ga_.inject({coding_.encode(P)});
  recordFrame(options_.tracking, e.detected, pose.T, pose.f.total, pose.fully_seen, &track_);
  e.time_ms = msSince(t0);
  return e;
}

}  // namespace vdock
