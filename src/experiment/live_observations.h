#pragma once
// Observation sources for the live docking loop (control/live_docking_loop.h), and the
// session recorder that makes a field run replayable.
//
// StereoImageObservations: a StereoSource (files, sequences, videos paired by order;
// cameras and GStreamer pipelines paired by arrival time; io/stereo_source.h) and the
// scenario's RM-GA (scenarioRmgaOptions, rendered_stereo_perception.h: the estimator
// settings the simulated runs use, no wall-time budget). A missing pair (a gap in a sequence, a
// late or dead stream, a pair too far apart in time) is an undetected observation (the estimator's
// missingFrame). The end of either source ends the input. A frame whose size differs from the
// calibration throws InputError naming the image and the calibration.
//
// RenderedReportedPoseObservations: the simulator renders the stereo pair from the pose the
// vehicle itself reports (LOCAL_POSITION_NED + heading: what vdock sim-vehicle sends), then
// the same RM-GA. A stand-in for the cameras when sim-vehicle's frames are not streamed;
// the reported pose enters the renderer only, never control. No report yet: a missing frame.
//
// SessionRecorder (optional for both): DIR/frames/L_000000.png, R_000000.png ... (the
// images as the estimator got them) and DIR/estimates.jsonl (one line per frame: frame,
// time_s, detected, fitness, position_mm, quaternion_wxyz, missing), so that
//   vdock estimate --left DIR/frames/L_%06d.png --right DIR/frames/R_%06d.png ...
// replays the estimates, and vdock dock --left/--right on the same frames replays the loop.

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "control/docking_scenario.h"
#include "control/live_docking_loop.h"
#include "estimate/pose_estimate.h"
#include "estimate/rmga/rmga_estimator.h"
#include "io/stereo_source.h"
#include "target/marker_model.h"

namespace vdock {

class RenderedStereoPerception;

class SessionRecorder {
 public:
  // Creates DIR/frames; throws InputError naming DIR when it cannot.
  explicit SessionRecorder(const std::filesystem::path& dir);
  ~SessionRecorder();
  void record(int frame, double time_s, const cv::Mat& left, const cv::Mat& right,
              const PoseEstimate& estimate, bool missing);
  int frames() const { return frames_; }

 private:
  std::filesystem::path dir_;
  std::FILE* estimates_ = nullptr;
  int frames_ = 0;
};

class StereoImageObservations : public ObservationSource {
 public:
  StereoImageObservations(std::unique_ptr<StereoSource> cameras, const StereoRig& rig,
                          const MarkerModel& marker, const RmgaOptions& options,
                          std::string calibration_name, SessionRecorder* recorder = nullptr);
  bool next(double time_s, MarkerObservation* observation) override;
  const PoseEstimate& lastEstimate() const { return last_; }
  int frames() const { return frames_; }
  int missingFrames() const { return missing_; }

 private:
  std::unique_ptr<StereoSource> cameras_;
  StereoRig rig_;
  RmgaEstimator estimator_;
  std::string calibration_name_;
  SessionRecorder* recorder_;
  PoseEstimate last_;
  int frames_ = 0, missing_ = 0;
};

class RenderedReportedPoseObservations : public ObservationSource {
 public:
  // `reported_pose` fills the vehicle's reported state (world m, yaw) and returns true, or
  // false when the vehicle has not reported one recently.
  RenderedReportedPoseObservations(const DockingScenario& scenario,
                                   std::function<bool(VehicleState*)> reported_pose,
                                   SessionRecorder* recorder = nullptr);
  ~RenderedReportedPoseObservations() override;
  bool next(double time_s, MarkerObservation* observation) override;
  const PoseEstimate& lastEstimate() const { return last_; }
  int frames() const { return frames_; }

 private:
  std::unique_ptr<RenderedStereoPerception> perception_;
  std::function<bool(VehicleState*)> reported_pose_;
  SessionRecorder* recorder_;
  PoseEstimate last_;
  int frames_ = 0;
};

}  // namespace vdock
