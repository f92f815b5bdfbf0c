#pragma once
// The Real-time Multi-step GA estimator (seeds 000/002) with vdock's additions:
// T_left_marker (marker frame to left camera frame, mm) of a marker of coloured spheres
// from a calibrated stereo pair.
//
// Per frame, a sequence of stages (each in its own file, docs/estimator.md "Stages"):
// tracking prediction and label maps (rmga_tracking.h), search (rmga_search.h),
// refinement (rmga_refinement.h), unobservable rotation (rmga_rotation.h), blob
// consistency (rmga_blob_consistency.h), the detection decision (rmga_detection.h),
// verification (rmga_verification.h, with `verify`), and the state carried to the next
// frame. Invalid options: the constructor throws std::invalid_argument naming the field.

#include <chrono>
#include <memory>
#include <string>

#include "estimate/blob_triangulation.h"
#include "estimate/marker_pose_estimator.h"
#include "estimate/rmga/centroid_refiner.h"
#include "estimate/rmga/genetic_search.h"
#include "estimate/rmga/marker_fitness.h"
#include "estimate/rmga/pose_refiner.h"
#include "estimate/rmga/pose_verification.h"
#include "estimate/rmga/rmga_blob_consistency.h"
#include "estimate/rmga/rmga_detection.h"
#include "estimate/rmga/rmga_refinement.h"
#include "estimate/rmga/rmga_rotation.h"
#include "estimate/rmga/rmga_search.h"
#include "estimate/rmga/rmga_stage.h"
#include "estimate/rmga/rmga_tracking.h"
#include "estimate/rmga/rmga_verification.h"
#include "geometry/chromosome.h"
#include "vision/label_map.h"

namespace vdock {

// The estimator's options by stage; each stage's struct states its knobs.
struct RmgaOptions {
  SearchOptions search;                     // the GA over the label maps
  RefinementOptions refinement;             // rim / silhouette refiners, keep-or-drop rule
  RotationOptions rotation;                 // the rotation two spheres leave open
  BlobConsistencyOptions blob_consistency;  // the pose against blob triangulation
  DetectionOptions detection;               // threshold and rim / located-centre confirmation
  bool verify = false;               // the verification stage decides `detected` (with frames only)
  VerificationOptions verification;  // its tests (pose_verification.h)
  HypothesesOptions hypotheses;      // the poses verified beside the estimate
  TrackingOptions tracking;          // region of interest, prediction, re-acquisition
  LabelMapOptions labels;            // the label maps every stage reads
  BlobTriangulationOptions blobs;    // blob triangulation (seeds, consistency, hypotheses)
  bool blob_cores = true;  // with frames, blob triangulation also pairs each blob's bright core

  // "" when valid, else one message naming the field ("rmga.refinement.max_move_mm must
  // be > 0").
  std::string validate() const;
  bool isValid(std::string* why = nullptr) const;
};

class RmgaEstimator : public MarkerPoseEstimator {
 public:
  // Throws std::invalid_argument (options.validate()'s message) on invalid options.
  RmgaEstimator(const StereoRig& rig, const MarkerModel& model, const RmgaOptions& options);

  PoseEstimate estimate(const cv::Mat& left_bgr, const cv::Mat& right_bgr) override;
  PoseEstimate missingFrame() override;
  void reset() override;
  std::string name() const override { return "rmga"; }

  // The stages on label maps already computed (benchmarks, experiments).
  PoseEstimate estimateFromLabels(const LabelMap& left, const LabelMap& right);

  // Moves the population by the camera's motion since the last frame:
  // T_new_old maps points of the old left camera frame into the new one.
  void predictCameraMotion(const Eigen::Isometry3d& T_new_old);

  const MarkerFitness& fitness() const { return fitness_; }
  const GeneticSearch& population() const { return ga_; }
  const ColorClassifier& classifier() const { return classifier_; }
  const LabelMap& leftLabels() const { return left_labels_; }
  const LabelMap& rightLabels() const { return right_labels_; }

 private:
  double geneFitness(const Gene& g) const;
  // Both label maps, within the tracking regions when `tracked`.
  void labelFrames(const cv::Mat& left_bgr, const cv::Mat& right_bgr, bool tracked);
  StageFrame stageFrame(const LabelMap& left, const LabelMap& right) const;
  // The blob-triangulation poses the search injects, as genes.
  std::vector<Gene> blobSeeds(const StageFrame& frame) const;
  // The search's best pose and its fitness.
  PoseState searchedPose() const;
  void writePose(const PoseState& pose, PoseEstimate* e) const;
  // The frame blob triangulation may search for bright cores in (nullptr: none).
  const cv::Mat* coreFrame(const cv::Mat* frame) const {
    return options_.blob_cores ? frame : nullptr;
  }

  StereoRig rig_;
  MarkerModel model_;
  RmgaOptions options_;
  GeneCoding coding_;
  ColorClassifier classifier_;
  MarkerFitness fitness_;
  PoseRefiner refiner_;
  CentroidRefiner centroid_refiner_;
  BlobTriangulation blobs_;
  GeneticSearch ga_;
  LabelMap left_labels_, right_labels_;
  // The frames being estimated (set by estimate() for the stages that read the images).
  const cv::Mat* frame_left_ = nullptr;
  const cv::Mat* frame_right_ = nullptr;
  TrackState track_;  // carried between frames
};

}  // namespace vdock
