#pragma once
// Recognition of a marker held still in front of the stereo rig, as the seeds measured it
// (seed 000 §3.1: ROV and marker fixed 600 mm apart; seed 002 §III: one minute of RM-GA
// per LED current): the simulator renders `frames` frames with fresh camera noise, and per
// frame two scores are taken:
//   - the seed-faithful fitness (sim/seed_fitness.h, frozen) of the TRUE pose: how well the
//     image supports the seed's score where the marker really is;
//   - vdock's RM-GA run on the images (a fixed number of generations per frame, carried
//     population as in the loop): its fitness F, F_hue, F_Bd, its estimate, and whether it
//     detected the marker within detection_limit_mm of the truth.
// The first warmup_frames frames let the RM-GA lock on and are not scored; the estimator
// starts cold (reset) for every condition. Only this experiment code compares with truth.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "control/relative_pose.h"
#include "estimate/pose_estimate.h"

namespace vdock {
namespace sim {
struct Scene;
class StereoRenderer;
}  // namespace sim
class RmgaEstimator;

struct RecognitionCondition {
  double ftu = 0;
  double lux = 0;
  // LED current per colour (mA); colours not listed are off.
  std::vector<std::pair<std::string, double>> led_current_ma = {
      {"red", 7.0}, {"green", 11.0}, {"blue", 2.0}};
  // The marker seen from the left camera (OpenCV frame, mm). Default: 600 mm straight
  // ahead, facing the camera (defaultMarkerPose()).
  Eigen::Isometry3d T_left_marker = defaultMarkerPose();

  static Eigen::Isometry3d defaultMarkerPose(double distance_mm = 600.0);
};

struct RecognitionOptions {
  int frames = 10;        // scored frames
  int warmup_frames = 3;  // unscored frames before them
  int generations = 9;    // RM-GA generations per frame
  double detection_limit_mm = 20.0;
  uint64_t seed = 1;  // camera noise and RM-GA streams
  // Keep the last scored frame's images and the RM-GA's estimate on it in the result
  // (for a fitness map of that frame).
  bool keep_last_frame = false;
};

struct RecognitionResult {
  int frames = 0;
  // Seed-faithful fitness at the true pose, mean over the scored frames.
  double seed_fitness = 0, seed_fitness_hue = 0, seed_fitness_bd = 0;
  // RM-GA, mean over the scored frames (0 counted where it found nothing).
  double fitness = 0, fitness_hue = 0, fitness_bd = 0;
  double detection_rate = 0;       // detected and within detection_limit_mm
  double position_error_mm = NAN;  // median over detected frames (NaN if none)
  // Mean estimate over the detected frames in the seed's axes (x depth, y horizontal,
  // z vertical, mm; yaw rad); NaN if none.
  RelativePose mean_estimate{NAN, NAN, NAN, NAN, NAN};
  RelativePose truth;  // the same for the true pose
  // With keep_last_frame: the last scored frame and the RM-GA's estimate on it.
  cv::Mat last_left, last_right;
  PoseEstimate last_estimate;
};

// Holds one renderer and one RM-GA estimator (both built once: the renderer's ray tables
// take ~0.5 s), so many conditions can be measured cheaply.
// A result as a row of a sharded run (experiment/shard.h), every field but the kept frame
// (images and estimate), numbers exact; and back (throws InputError naming the field).
nlohmann::json recognitionResultJson(const RecognitionResult& r);
RecognitionResult recognitionResultFromJson(const nlohmann::json& j);

class MarkerRecognitionProbe {
 public:
  MarkerRecognitionProbe();
  ~MarkerRecognitionProbe();
  RecognitionResult measure(const RecognitionCondition& condition,
                            const RecognitionOptions& options);
  // The scene rendered (its rig and marker are the estimator's).
  const sim::Scene& scene() const { return *scene_; }

 private:
  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::StereoRenderer> renderer_;
};

}  // namespace vdock
