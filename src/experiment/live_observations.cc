#include "experiment/live_observations.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "experiment/rendered_stereo_perception.h"

namespace vdock {

SessionRecorder::SessionRecorder(const std::filesystem::path& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir_ / "frames", ec);
  if (ec)
    throw InputError(dir_.string(), "", "cannot create the recording folder: " + ec.message());
  estimates_ = std::fopen((dir_ / "estimates.jsonl").c_str(), "w");
  if (!estimates_) throw InputError((dir_ / "estimates.jsonl").string(), "", "cannot create");
}

SessionRecorder::~SessionRecorder() {
  if (estimates_) std::fclose(estimates_);
}

void SessionRecorder::record(int frame, double time_s, const cv::Mat& left, const cv::Mat& right,
                             const PoseEstimate& e, bool missing) {
  if (!missing && !left.empty() && !right.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "L_%06d.png", frame);
    cv::imwrite((dir_ / "frames" / name).string(), left);
    std::snprintf(name, sizeof name, "R_%06d.png", frame);
    cv::imwrite((dir_ / "frames" / name).string(), right);
  }
  const Eigen::Vector3d t = e.T_left_marker.translation();
  Eigen::Quaterniond q(Eigen::Matrix3d(e.T_left_marker.linear()));
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const nlohmann::json j = {{"frame", frame},
                            {"time_s", time_s},
                            {"missing", missing},
                            {"detected", e.detected},
                            {"fitness", e.fitness},
                            {"position_mm", {t.x(), t.y(), t.z()}},
                            {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
  std::fprintf(estimates_, "%s\n", j.dump().c_str());
  std::fflush(estimates_);
  ++frames_;
}

StereoImageObservations::StereoImageObservations(std::unique_ptr<StereoSource> cameras,
                                                 const StereoRig& rig, const MarkerModel& marker,
                                                 const RmgaOptions& options,
                                                 std::string calibration_name,
                                                 SessionRecorder* recorder)
    : cameras_(std::move(cameras)),
      rig_(rig),
      estimator_(rig, marker, options),
      calibration_name_(std::move(calibration_name)),
      recorder_(recorder) {}

bool StereoImageObservations::next(double time_s, MarkerObservation* o) {
  StereoFrame pair;
  if (!cameras_->next(&pair)) return false;
  const SourceFrame& fl = pair.left;
  const SourceFrame& fr = pair.right;
  const bool missing = pair.missing || fl.missing || fr.missing;
  if (missing) {
    last_ = estimator_.missingFrame();
    ++missing_;
  } else {
    auto check = [&](const cv::Mat& img, const PinholeCamera& cam, const std::string& name,
                     const char* which) {
      if (img.cols != cam.width() || img.rows != cam.height())
        throw InputError(name, "",
                         "image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                             " but the calibration " + calibration_name_ + " gives " +
                             std::to_string(cam.width()) + "x" + std::to_string(cam.height()) +
                             " for the " + which + " camera");
    };
    check(fl.bgr, rig_.left, fl.name, "left");
    check(fr.bgr, rig_.right, fr.name, "right");
    last_ = estimator_.estimate(fl.bgr, fr.bgr);
  }
  if (recorder_) recorder_->record(frames_, time_s, fl.bgr, fr.bgr, last_, missing);
  ++frames_;
  *o = MarkerObservation{};
  o->detected = last_.detected;
  o->fitness = last_.fitness;
  o->T_left_marker = last_.T_left_marker;
  o->time_s = time_s;
  return true;
}

RenderedReportedPoseObservations::RenderedReportedPoseObservations(
    const DockingScenario& scenario, std::function<bool(VehicleState*)> reported_pose,
    SessionRecorder* recorder)
    : perception_(std::make_unique<RenderedStereoPerception>(scenario)),
      reported_pose_(std::move(reported_pose)),
      recorder_(recorder) {}

RenderedReportedPoseObservations::~RenderedReportedPoseObservations() = default;

bool RenderedReportedPoseObservations::next(double time_s, MarkerObservation* o) {
  VehicleState reported;
  *o = MarkerObservation{};
  o->time_s = time_s;
  if (!reported_pose_(&reported)) {
    last_ = PoseEstimate{};
    if (recorder_) recorder_->record(frames_, time_s, {}, {}, last_, true);
    ++frames_;
    return true;
  }
  *o = perception_->observe(time_s, reported);
  last_ = perception_->lastFrame().estimate;
  if (recorder_)
    recorder_->record(frames_, time_s, perception_->lastFrame().left_bgr,
                      perception_->lastFrame().right_bgr, last_, false);
  ++frames_;
  return true;
}

}  // namespace vdock
