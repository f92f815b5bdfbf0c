#pragma once
// Pinhole camera with OpenCV's distortion model.
//
// Projection of a point p = (X, Y, Z) in the camera frame (OpenCV: x right, y down,
// z forward), with x = X/Z, y = Y/Z, r^2 = x^2 + y^2:
//   radial = (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
//   x' = x radial + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y' = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y
//   u = fx x' + s y' + cx,  v = fy y' + cy
// which is cv::projectPoints for 4, 5 or 8 coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]]).

#include <array>

#include <Eigen/Core>

namespace vdock {

struct Distortion {
  // k1, k2, p1, p2, k3, k4, k5, k6 (unused ones are zero).
  std::array<double, 8> coeffs{};
  double k1() const { return coeffs[0]; }
  double k2() const { return coeffs[1]; }
  double p1() const { return coeffs[2]; }
  double p2() const { return coeffs[3]; }
  double k3() const { return coeffs[4]; }
  bool isZero() const;
};

class PinholeCamera {
 public:
  PinholeCamera() = default;
  PinholeCamera(int width, int height, const Eigen::Matrix3d& K, const Distortion& D = {});

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix3d& K() const { return K_; }
  const Distortion& distortion() const { return D_; }
  double fx() const { return K_(0, 0); }
  double fy() const { return K_(1, 1); }
  double cx() const { return K_(0, 2); }
  double cy() const { return K_(1, 2); }

  // Pixel of a point in the camera frame. Requires p.z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const;

  // Pixel and its Jacobian d(uv)/d(p_cam). Requires p.z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam, Eigen::Matrix<double, 2, 3>* J) const;

  // Distorts normalised coordinates (x, y) = (X/Z, Y/Z) and maps them to pixels.
  Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& xy) const;

  // Inverse of normalizedToPixel (iterative, as cv::undistortPoints); returns the
  // normalised coordinates of the ray through the pixel.
  Eigen::Vector2d pixelToNormalized(const Eigen::Vector2d& uv) const;

  // Unit-Z ray direction (x, y, 1) through a pixel.
  Eigen::Vector3d pixelToRay(const Eigen::Vector2d& uv) const;

  bool inImage(const Eigen::Vector2d& uv, double margin = 0.0) const;

 private:
  int width_ = 0;
  int height_ = 0;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  Distortion D_;
};

}  // namespace vdock
