#include "camera/stereo_rig.h"

#include <cmath>
#include <string>

#include <Eigen/SVD>
#include <opencv2/core.hpp>

#include "core/error.h"

namespace vdock {

namespace {

cv::FileStorage openForRead(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "", "file not found");
  try {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    if (!fs.isOpened()) throw InputError(path.string(), "", "cannot open as OpenCV FileStorage");
    return fs;
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), "",
                     std::string("not a valid OpenCV FileStorage file: ") + e.err);
  }
}

int readPositiveInt(const cv::FileStorage& fs, const std::string& field, const std::string& src,
                    bool required = true, int fallback = 0) {
  const cv::FileNode n = fs[field];
  if (n.empty() || n.isNone()) {
    if (required) throw InputError(src, field, "missing (expected a positive integer)");
    return fallback;
  }
  if (!n.isInt() && !n.isReal()) throw InputError(src, field, "expected a positive integer");
  const double v = static_cast<double>(n);
  if (!std::isfinite(v) || v < 1 || v != std::floor(v) || v > 100000)
    throw InputError(src, field, "expected a positive integer");
  return static_cast<int>(v);
}

cv::Mat readMat(const cv::FileStorage& fs, const std::string& field, const std::string& src) {
  const cv::FileNode n = fs[field];
  if (n.empty() || n.isNone()) throw InputError(src, field, "missing");
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception& e) {
    throw InputError(src, field, std::string("not a matrix: ") + e.err);
  }
  if (m.empty()) throw InputError(src, field, "expected an OpenCV matrix (!!opencv-matrix)");
  m.convertTo(m, CV_64F);
  if (!cv::checkRange(m)) throw InputError(src, field, "contains non-finite values");
  return m;
}

Eigen::Matrix3d readK(const cv::FileStorage& fs, const std::string& field, const std::string& src) {
  const cv::Mat m = readMat(fs, field, src);
  if (m.rows != 3 || m.cols != 3) throw InputError(src, field, "expected a 3x3 matrix");
  Eigen::Matrix3d K;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = m.at<double>(r, c);
  if (!(K(0, 0) > 0 && K(1, 1) > 0) || K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 ||
      std::abs(K(2, 2) - 1.0) > 1e-9)
    throw InputError(src, field,
                     "expected a camera matrix [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  return K;
}

Distortion readD(const cv::FileStorage& fs, const std::string& field, const std::string& src) {
  Distortion D;
  const cv::FileNode n = fs[field];
  if (n.empty() || n.isNone()) throw InputError(src, field, "missing (use [0,0,0,0,0] for none)");
  const cv::Mat m = readMat(fs, field, src);
  const int count = static_cast<int>(m.total());
  if ((m.rows != 1 && m.cols != 1) || (count != 4 && count != 5 && count != 8))
    throw InputError(src, field,
                     "expected 4, 5 or 8 distortion coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]])");
  for (int i = 0; i < count; ++i) D.coeffs[i] = m.at<double>(i);
  return D;
}

void checkImageInside(const PinholeCamera& cam, const std::string& src, const std::string& field) {
  if (cam.cx() < 0 || cam.cx() > cam.width() || cam.cy() < 0 || cam.cy() > cam.height())
    throw InputError(src, field, "principal point lies outside the image");
}

cv::Mat toCv(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

cv::Mat distortionToCv(const Distortion& D) {
  const bool rational = D.coeffs[5] != 0 || D.coeffs[6] != 0 || D.coeffs[7] != 0;
  cv::Mat out(1, rational ? 8 : 5, CV_64F);
  for (int i = 0; i < out.cols; ++i) out.at<double>(i) = D.coeffs[i];
  return out;
}

cv::FileStorage openForWrite(const std::filesystem::path& path) {
  std::string name = path.string();
  const auto ext = path.extension().string();
  int flags = cv::FileStorage::WRITE;
  if (ext != ".yaml" && ext != ".yml" && ext != ".json" && ext != ".xml")
    flags |= cv::FileStorage::FORMAT_YAML;
  cv::FileStorage fs(name, flags);
  if (!fs.isOpened()) throw InputError(name, "", "cannot write file");
  return fs;
}

}  // namespace

StereoRig readStereoRig(const std::filesystem::path& path) {
  const std::string src = path.string();
  cv::FileStorage fs = openForRead(path);
  const int w = readPositiveInt(fs, "image_width", src);
  const int h = readPositiveInt(fs, "image_height", src);
  const int w2 = readPositiveInt(fs, "image_width2", src, false, w);
  const int h2 = readPositiveInt(fs, "image_height2", src, false, h);
  StereoRig rig;
  rig.left = PinholeCamera(w, h, readK(fs, "K1", src), readD(fs, "D1", src));
  rig.right = PinholeCamera(w2, h2, readK(fs, "K2", src), readD(fs, "D2", src));
  checkImageInside(rig.left, src, "K1");
  checkImageInside(rig.right, src, "K2");

  const cv::Mat R = readMat(fs, "R", src);
  if (R.rows != 3 || R.cols != 3) throw InputError(src, "R", "expected a 3x3 rotation matrix");
  const cv::Mat T = readMat(fs, "T", src);
  if (T.total() != 3) throw InputError(src, "T", "expected a 3-vector (mm)");
  Eigen::Matrix3d Re;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Re(r, c) = R.at<double>(r, c);
  if (!(Re.transpose() * Re).isApprox(Eigen::Matrix3d::Identity(), 1e-4) ||
      std::abs(Re.determinant() - 1.0) > 1e-4)
    throw InputError(src, "R", "not a rotation matrix (R^T R != I or det(R) != 1)");
  // Re-orthonormalise: files store R to limited precision.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Re, Eigen::ComputeFullU | Eigen::ComputeFullV);
  rig.T_right_left.linear() = svd.matrixU() * svd.matrixV().transpose();
  rig.T_right_left.translation() =
      Eigen::Vector3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  if (rig.baselineMm() < 1e-6) throw InputError(src, "T", "zero baseline: not a stereo pair");
  return rig;
}

void writeStereoRig(const std::filesystem::path& path, const StereoRig& rig) {
  cv::FileStorage fs = openForWrite(path);
  fs << "image_width" << rig.left.width() << "image_height" << rig.left.height();
  if (rig.right.width() != rig.left.width() || rig.right.height() != rig.left.height())
    fs << "image_width2" << rig.right.width() << "image_height2" << rig.right.height();
  fs << "K1" << toCv(rig.left.K()) << "D1" << distortionToCv(rig.left.distortion());
  fs << "K2" << toCv(rig.right.K()) << "D2" << distortionToCv(rig.right.distortion());
  fs << "R" << toCv(rig.T_right_left.linear());
  fs << "T" << toCv(rig.T_right_left.translation());
  fs.release();
}

PinholeCamera readCamera(const std::filesystem::path& path) {
  const std::string src = path.string();
  cv::FileStorage fs = openForRead(path);
  PinholeCamera cam(readPositiveInt(fs, "image_width", src),
                    readPositiveInt(fs, "image_height", src), readK(fs, "K", src),
                    readD(fs, "D", src));
  checkImageInside(cam, src, "K");
  return cam;
}

void writeCamera(const std::filesystem::path& path, const PinholeCamera& cam) {
  cv::FileStorage fs = openForWrite(path);
  fs << "image_width" << cam.width() << "image_height" << cam.height();
  fs << "K" << toCv(cam.K()) << "D" << distortionToCv(cam.distortion());
  fs.release();
}

}  // namespace vdock
