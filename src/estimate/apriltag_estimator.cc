#include "estimate/apriltag_estimator.h"

#include <chrono>
#include <cstdlib>

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <apriltag/tag36h11.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace vdock {

struct AprilTagEstimator::Detector {
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  ~Detector() {
    if (detector) apriltag_detector_destroy(detector);
    if (family) tag36h11_destroy(family);
  }
};

AprilTagEstimator::AprilTagEstimator(const StereoRig& rig, const MarkerModel& model,
                                     const AprilTagOptions& options)
    : detector_(std::make_unique<Detector>()), left_(rig.left), options_(options) {
  if (!model.box) throw InputError("marker", "box", "the AprilTag baseline needs a marker box");
  Eigen::Isometry3d T_marker_tag = Eigen::Isometry3d::Identity();
  T_marker_tag.translation() =
      model.box->center_mm - Eigen::Vector3d(0, 0, 0.5 * model.box->size_mm.z());
  T_tag_marker_ = T_marker_tag.inverse();
  detector_->family = tag36h11_create();
  detector_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(detector_->detector, detector_->family, options.max_hamming);
  detector_->detector->quad_decimate = static_cast<float>(options.quad_decimate);
  detector_->detector->nthreads = 1;
  cv::Mat K(3, 3, CV_64F), D(1, 8, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = left_.K()(r, c);
  for (int i = 0; i < 8; ++i) D.at<double>(0, i) = left_.distortion().coeffs[i];
  cv::initUndistortRectifyMap(K, D, cv::noArray(), K, cv::Size(left_.width(), left_.height()),
                              CV_16SC2, map1_, map2_);
}

AprilTagEstimator::~AprilTagEstimator() = default;

PoseEstimate AprilTagEstimator::estimate(const cv::Mat& left_bgr, const cv::Mat& /*right*/) {
  const auto t0 = std::chrono::steady_clock::now();
  PoseEstimate out;
  cv::Mat gray, und;
  cv::cvtColor(left_bgr, gray, cv::COLOR_BGR2GRAY);
  cv::remap(gray, und, map1_, map2_, cv::INTER_LINEAR);
  image_u8_t im{und.cols, und.rows, static_cast<int32_t>(und.step), und.data};
  zarray_t* dets = apriltag_detector_detect(detector_->detector, &im);
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* det;
    zarray_get(dets, i, &det);
    if (det->id != options_.tag_id) continue;
    apriltag_detection_info_t info{det,
                                   options_.tag_size_mm,
                                   left_.K()(0, 0),
                                   left_.K()(1, 1),
                                   left_.K()(0, 2),
                                   left_.K()(1, 2)};
    apriltag_pose_t pose{nullptr, nullptr};
    estimate_tag_pose(&info, &pose);  // the lower-error pose of the two
    Eigen::Isometry3d T_left_tag = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T_left_tag.linear()(r, c) = pose.R->data[r * 3 + c];
      T_left_tag.translation()[r] = pose.t->data[r];
    }
    std::free(pose.R);  // matd_destroy lives in libapriltag-utils; a matd_t is one block
    std::free(pose.t);
    out.detected = true;
    out.fitness = 1.0;
    out.T_left_marker = T_left_tag * T_tag_marker_;
    break;
  }
  apriltag_detections_destroy(dets);
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace vdock
