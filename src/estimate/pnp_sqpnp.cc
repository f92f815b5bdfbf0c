#include "estimate/pnp_sqpnp.h"

#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace vdock {

int pnpSqpnp(const std::vector<Eigen::Vector2d>& x_norm, const std::vector<Eigen::Vector3d>& p_obj,
             Eigen::Isometry3d* T_cam_obj) {
  const size_t n = p_obj.size();
  if (n < 3 || x_norm.size() != n) return 0;
  std::vector<cv::Point3d> object(n);
  std::vector<cv::Point2d> image(n);
  for (size_t i = 0; i < n; ++i) {
    object[i] = {p_obj[i].x(), p_obj[i].y(), p_obj[i].z()};
    image[i] = {x_norm[i].x(), x_norm[i].y()};
  }
  cv::Mat rvec, tvec;
  bool ok = false;
  try {
    ok = cv::solvePnP(object, image, cv::Matx33d::eye(), cv::noArray(), rvec, tvec, false,
                      cv::SOLVEPNP_SQPNP);
  } catch (const cv::Exception&) {
    return 0;
  }
  if (!ok) return 0;
  cv::Matx33d R_cv;
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R;
  cv::cv2eigen(cv::Mat(R_cv), R);
  T_cam_obj->setIdentity();
  T_cam_obj->linear() = R;
  T_cam_obj->translation() << tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2);
  return T_cam_obj->matrix().allFinite() ? 1 : 0;
}

}  // namespace vdock
