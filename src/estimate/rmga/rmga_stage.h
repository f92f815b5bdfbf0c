#pragma once
// What the RM-GA's per-frame stages share: the frame they read (StageFrame) and the pose
// state each stage takes and hands on (PoseState). Poses are T_left_marker (marker frame
// to left camera frame, mm); fitness values are F in [0, 1] (marker_fitness.h).

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "estimate/blob_triangulation.h"
#include "estimate/rmga/centroid_refiner.h"
#include "estimate/rmga/marker_fitness.h"
#include "estimate/rmga/pose_refiner.h"
#include "target/marker_model.h"
#include "vision/label_map.h"

namespace vdock {

// One frame as the stages read it, and the estimator's tools (all const).
struct StageFrame {
  const StereoRig& rig;
  const MarkerModel& model;
  const MarkerFitness& fitness;  // set to this frame's label maps
  const CentroidRefiner& centroid_refiner;
  const PoseRefiner& silhouette_refiner;
  const BlobTriangulation& blobs;
  const LabelMap& left;
  const LabelMap& right;
  // The BGR frames (both null when estimating from label maps alone).
  const cv::Mat* frame_left = nullptr;
  const cv::Mat* frame_right = nullptr;
  // The frames blob triangulation searches bright cores in (null: none).
  const cv::Mat* cores_left = nullptr;
  const cv::Mat* cores_right = nullptr;

  bool hasFrames() const { return frame_left && frame_right; }
};

// The pose a frame's stages settle on, and what is known of it.
struct PoseState {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // T_left_marker, mm
  FitnessValue f;                                       // F at T
  std::vector<int> rim_views;  // views (0-2) per sphere the rim fit measured at T (empty: none)
  double rim_rms_px = 0.0;     // the rim fit's rms residual, px
  bool on_good_rims = false;   // T is a rim fit that confirms a detection by itself
  bool observable = true;      // at least two spheres seen: T is constrained
  bool fully_seen = true;      // every sphere seen (T's rotation may serve as a prior)
  bool on_located_centres = false;  // T is fitted to every sphere's located centre
  bool located = false;             // every sphere located on the frames in both views
  double located_rms_px = 0.0;      // rms of the fit to the located centres, px
  // Poses settled on by a stage, in order: each is carried into the next frame's GA
  // population.
  std::vector<Eigen::Isometry3d> carried;

  // Takes P as the pose (its fitness re-evaluated) and carries it.
  void adopt(const Eigen::Isometry3d& P, const MarkerFitness& fitness) {
    T = P;
    f = fitness.evaluate(T);
    carried.push_back(T);
  }
};

// The indices of the spheres the rim fit measured in both views (views == 2).
inline std::vector<int> spheresOnBothRims(const std::vector<int>& views) {
  std::vector<int> both;
  for (size_t s = 0; s < views.size(); ++s)
    if (views[s] == 2) both.push_back(static_cast<int>(s));
  return both;
}

}  // namespace vdock
