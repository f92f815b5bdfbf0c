#pragma once
// Tracking and prediction stage of the RM-GA: the state carried between frames.
//
// TrackState holds whether the estimator is tracking (last frame detected), the last pose
// and its inter-frame motion, the last fitness and whether every sphere was seen. Before a
// frame, predictTrack moves the last pose by that motion (constant velocity); while
// tracking, only a region of interest around it is labelled (trackingRegion: the spheres'
// disks grown by roi_margin_px); a frame whose F falls below reacquire_below_fraction of
// the last is searched again on the whole frame as if lost (shouldReacquire). Poses
// T_left_marker in mm; the motion is T_k * T_{k-1}^-1. Evidence: docs/estimator.md,
// "Tracking and prediction".

#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "target/marker_model.h"

namespace vdock {

struct TrackingOptions {
  bool roi = true;                        // label only a region of interest while tracking
  double roi_margin_px = 48.0;            // the region: each sphere's disk grown by this (px), >= 0
  double roi_radius_scale = 1.6;          // ... after scaling its radius by this (glow), >= 1
  bool predict_motion = true;             // move the population and region by the last motion
  double reacquire_below_fraction = 0.8;  // search the whole frame again when F falls below
                                          // this fraction of the last frame's, [0, 1]

  std::string validate() const;  // "" or "field must be ..." (field relative to tracking.)
};

struct TrackState {
  int frames_lost = 0;     // consecutive frames without a detection (search restarts on it)
  bool cold = true;        // no frame estimated since construction or reset()
  bool have_last = false;  // the last frame was detected: track in a region of interest
  Eigen::Isometry3d last_T = Eigen::Isometry3d::Identity();  // its pose (or its prediction)
  bool have_velocity = false;  // two consecutive detections: a motion to predict with
  Eigen::Isometry3d velocity = Eigen::Isometry3d::Identity();  // T_k * T_{k-1}^-1
  double last_fitness = 0.0;     // F of the last detected frame (0 when not detected)
  bool last_fully_seen = false;  // the last detection saw every sphere

  bool lost() const { return cold || frames_lost > 0; }
  // The pose whose rotation is the unobservable rotation's prior (null: none).
  const Eigen::Isometry3d* rotationPrior() const {
    return last_fully_seen && have_last ? &last_T : nullptr;
  }
};

// The part of camera `cam`'s image to label while tracking the pose T_cam_marker (the whole
// image when a sphere is too close to or behind the camera).
cv::Rect trackingRegion(const PinholeCamera& cam, const MarkerModel& model,
                        const Eigen::Isometry3d& T_cam_marker, const TrackingOptions& options);

// Whether the last motion is to be applied before this frame (then last_T is moved by it;
// the caller moves the population by state.velocity).
bool predictTrack(const TrackingOptions& options, TrackState* state);

// Whether a tracked frame's fitness fell far enough to search the whole frame again.
bool shouldReacquire(const TrackingOptions& options, bool tracked, double fitness,
                     double fitness_before);
// The state for that search: as if lost (blob seeds, more immigrants).
void markReacquiring(TrackState* state);

// After a frame: the estimate's verdict, pose, fitness and whether every sphere was seen.
void recordFrame(const TrackingOptions& options, bool detected, const Eigen::Isometry3d& T,
                 double fitness, bool fully_seen, TrackState* state);
// A frame that did not arrive.
void recordMissingFrame(TrackState* state);

}  // namespace vdock
