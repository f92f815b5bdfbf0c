#pragma once
// `--method blobs`: the blob-triangulation baseline as a MarkerPoseEstimator. It keeps
// no state between frames; its fitness is F at the aligned pose, so that detection
// means the same thing for every method.

#include "estimate/blob_triangulation.h"
#include "estimate/marker_pose_estimator.h"
#include "estimate/rmga/marker_fitness.h"
#include "vision/label_map.h"

namespace vdock {

class BlobEstimator : public MarkerPoseEstimator {
 public:
  BlobEstimator(const StereoRig& rig, const MarkerModel& model, double threshold = 0.4,
                const LabelMapOptions& labels = {}, const BlobTriangulationOptions& options = {});

  PoseEstimate estimate(const cv::Mat& left_bgr, const cv::Mat& right_bgr) override;
  PoseEstimate missingFrame() override { return {}; }
  void reset() override {}
  std::string name() const override { return "blobs"; }

 private:
  ColorClassifier classifier_;
  MarkerFitness fitness_;
  BlobTriangulation blobs_;
  LabelMapOptions label_options_;
  double threshold_;
  LabelMap left_, right_;
};

}  // namespace vdock
