#pragma once
// The verification of several pose hypotheses for one stereo frame: which of them
// explain both images, and whether the images leave only one pose.
//
// Each candidate (T_left_marker: marker frame to left camera frame, mm) is verified
// (pose_verification.h); a candidate within one sphere radius of a verified one (every
// sphere, largestSphereShiftRadii) is a copy and skipped. The frame's verdict is
// verified when at least one candidate is, and every verified candidate puts each
// sphere within two radii of where the first verified candidate puts it (a sphere's
// image moved by its diameter is another pose); the first verified candidate is then
// reported, with its verification. Two verified candidates further apart are two poses
// that explain the images: not verified, with both named in the reason. No candidate
// verified: the first candidate's verification and its reason.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "estimate/rmga/pose_verification.h"
#include "target/marker_model.h"

namespace vdock {

struct HypothesesVerdict {
  bool verified = false;
  int chosen = -1;            // index of the reported candidate (-1: none verified)
  int verified_count = 0;     // candidates that passed the verification
  VerificationResult result;  // the reported candidate's (or the first's) verification
  std::string reason;         // why not verified ("" when verified)
};

// `first`, when given, is the verification of candidates[0] already made (not repeated).
HypothesesVerdict verifyHypotheses(const StereoRig& rig, const MarkerModel& model,
                                   const std::vector<Eigen::Isometry3d>& candidates,
                                   const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                   const VerificationOptions& options,
                                   const VerificationResult* first = nullptr);

// The largest distance, over the spheres, between where poses A and B put a sphere's
// centre, in units of that sphere's radius.
double largestSphereShiftRadii(const MarkerModel& model, const Eigen::Isometry3d& A,
                               const Eigen::Isometry3d& B);

}  // namespace vdock
