#pragma once
// The learned detector of the refuelling connector (issue 5): a small single-stage
// CNN (learn/connector_net.h; libtorch, CPU) gives the rim ellipse's centre, its size
// and shape and the slot pattern's angle from a 160-pixel-wide grey copy of the
// frame; the classic detector's sub-pixel edge machinery, seeded by it
// (refineConnectorDetection), then gives rim and bore ellipses, edge points and slots
// as accurate as the classic detector's. When the refinement fails (edges too weak or
// cut off), the detection is the strongest peak's own ellipses and slots (coarse: a few
// pixels), with edge points sampled on them.
//
// The network is trained by `vdock train-detector` on simulated frames (see
// learn/connector_detector_training.h); weights in data/models/.
//
// Cost: about 1 ms for the network and 1-3 ms for the refinement per 640x480 frame on
// one core (torch threads are a process-wide setting: setTorchThreads).
//
// Copies share the loaded network; detect() is const and may be wrapped in a
// std::function<ConnectorDetection(const cv::Mat&)>.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "target/connector_model.h"
#include "vision/connector_detector.h"

namespace vdock {

// Columns of the network's input image; rows follow the frame's aspect, padded to a
// multiple of 8.
constexpr int kConnectorNetInputWidth = 160;

// The network's input: the frame in grey, area-downscaled to kConnectorNetInputWidth
// columns (scale s = 160 / cols on both axes; frame pixel p maps to (p + 0.5) s - 0.5),
// bottom rows padded by replication to a multiple of 8. CV_8UC1.
cv::Mat connectorNetInput(const cv::Mat& image);
double connectorNetScale(const cv::Size& image_size);

// What the network says, in frame pixels.
struct CoarseConnector {
  bool found = false;
  double score = 0;  // peak of the centre heat map, 0..1
  cv::RotatedRect rim_ellipse;
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();
  std::vector<double> slot_angle_rad;  // image angle of each model slot, model order
};

struct LearnedConnectorOptions {
  double min_score = 0.3;  // heat-map peak below which nothing is reported
  int max_candidates = 3;  // heat-map peaks (3x3 local maxima) refined, strongest first
  bool refine = true;      // false: the network's coarse detection only
  bool fallback_to_coarse = true;
  // > 0: 1-sigma error of the coarse ellipse (frame pixels; the network sees the frame
  // at a quarter of 640 columns), given to the pose as ConnectorDetection::edge_sigma_px.
  double coarse_sigma_px = 3.0;
  ConnectorDetectorOptions refinement;  // the edge search's settings
};

struct LearnedConnectorResult {
  CoarseConnector coarse;
  ConnectorDetection detection;
  bool refined = false;  // detection from the sub-pixel edges (else coarse or none)
};

class LearnedConnectorDetector {
 public:
  // Throws InputError naming `path` when it is missing or not a connector detector
  // model of this build's format.
  static LearnedConnectorDetector load(const std::filesystem::path& path);

  // `image` is 8-bit BGR or grey, any size (640x480 and 1280x720 are what it was
  // trained at the field of view of).
  ConnectorDetection detect(const cv::Mat& image, const ConnectorModel& model) const;
  LearnedConnectorResult detectWithDetails(const cv::Mat& image, const ConnectorModel& model) const;
  // The strongest heat-map peak, and the up to max_count strongest local maxima.
  CoarseConnector coarse(const cv::Mat& image, const ConnectorModel& model) const;
  std::vector<CoarseConnector> candidates(const cv::Mat& image, const ConnectorModel& model,
                                          int max_count) const;

  LearnedConnectorOptions& options() { return options_; }
  const LearnedConnectorOptions& options() const { return options_; }
  const std::filesystem::path& path() const { return path_; }

  // Inference runs a copy of the network with every BatchNorm folded into its
  // convolution, straight on oneDNN; the largest difference of its output maps from
  // the trained module's on a fixed random input (a check of the folding).
  double foldedNetworkDeviation() const;

  struct Network;  // libtorch module (learned_connector_detector.cc)

 private:
  std::shared_ptr<Network> net_;
  std::filesystem::path path_;
  LearnedConnectorOptions options_;
};

// The committed weights: $VDOCK_MODEL_DIR/connector_detector.pt when that variable is
// set, else data/models/connector_detector.pt in the directory of the executable
// (default: /proc/self/exe) or its parent when it exists there (the build tree's
// vdock is build/vdock), else in the source tree this was built from.
std::filesystem::path defaultConnectorDetectorPath(const std::filesystem::path& exe_path = {});

// torch::set_num_threads (process-wide), without including libtorch.
void setTorchThreads(int threads);

}  // namespace vdock
