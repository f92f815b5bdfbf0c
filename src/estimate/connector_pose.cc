#include "estimate/connector_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "vision/slot_pattern.h"

namespace vdock {
namespace {

constexpr double kPi = std::numbers::pi;

cv::Mat cameraMatrix(const PinholeCamera& cam) {
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K()(r, c);
  return K;
}

cv::Mat distCoeffs(const PinholeCamera& cam) {
  cv::Mat D(1, 8, CV_64F);
  for (int i = 0; i < 8; ++i) D.at<double>(0, i) = cam.distortion().coeffs[i];
  return D;
}

Eigen::Isometry3d fromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
    T.translation()(r) = tvec.at<double>(r);
  }
  return T;
}

struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0;  // n . p = d, n pointing away from the camera (d > 0)
};

// Axes in a plane: e1, e2 orthonormal in it, origin its point nearest the camera; a
// pixel's ray meets the plane at onPlane (those axes' coordinates, mm).
struct PlaneAxes {
  explicit PlaneAxes(const Plane& plane) : plane(plane) {
    const Eigen::Vector3d ref =
        std::fabs(plane.n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    e1 = (ref - ref.dot(plane.n) * plane.n).normalized();
    e2 = plane.n.cross(e1);
    origin = plane.d * plane.n;
  }
  Eigen::Vector2d onPlane(const PinholeCamera& cam, const Eigen::Vector2d& uv) const {
    const Eigen::Vector3d r = cam.pixelToRay(uv);
    const Eigen::Vector3d p = r * (plane.d / plane.n.dot(r)) - origin;
    return Eigen::Vector2d(p.dot(e1), p.dot(e2));
  }
  Plane plane;
  Eigen::Vector3d e1, e2, origin;
};

Plane fitPlaneLeastSquares(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Plane pl;
  pl.n = es.eigenvectors().col(0);
  if (pl.n.dot(mean) < 0) pl.n = -pl.n;
  pl.d = pl.n.dot(mean);
  return pl;
}

// Bilinear grey level; NaN off the image (unknown to the notch search).
// checked = false: the caller has checked that (x, y) and (x + 1, y + 1) are inside.
double gray(const cv::Mat& img, double x, double y, bool checked = true) {
  if (checked && (x < 1 || y < 1 || x > img.cols - 2 || y > img.rows - 2))
    return std::numeric_limits<double>::quiet_NaN();
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int yy, int xx) { return static_cast<double>(img.at<uint8_t>(yy, xx)); };
  return (at(y0, x0) * (1 - fx) + at(y0, x0 + 1) * fx) * (1 - fy) +
         (at(y0 + 1, x0) * (1 - fx) + at(y0 + 1, x0 + 1) * fx) * fy;
}

// Inside the ellipse scaled by `scale` about its centre: the test of many pixels
// against one ellipse, its angle's cosine and sine taken once.
class InsideEllipse {
 public:
  InsideEllipse(const cv::RotatedRect& r, double scale)
      : cx_(r.center.x),
        cy_(r.center.y),
        cs_(std::cos(r.angle * kPi / 180.0)),
        sn_(std::sin(r.angle * kPi / 180.0)),
        a_(0.5 * r.size.width * scale),
        b_(0.5 * r.size.height * scale) {}
  bool operator()(double u, double v) const {
    const double dx = u - cx_, dy = v - cy_;
    const double qx = cs_ * dx + sn_ * dy;
    const double qy = -sn_ * dx + cs_ * dy;
    return qx * qx / (a_ * a_) + qy * qy / (b_ * b_) < 1.0;
  }

 private:
  double cx_, cy_, cs_, sn_, a_, b_;
};

// Circle fit in the plane (2D points): common centre, one radius per point set.
// centre_cov: the centre's covariance, rms residual^2 (H^-1) of the last step.
bool fitConcentricCircles(const std::vector<Eigen::Vector2d>& outer,
                          const std::vector<Eigen::Vector2d>& inner, Eigen::Vector2d* centre,
                          double* r_outer, double* r_inner, Eigen::Matrix2d* centre_cov) {
  if (outer.size() < 10) return false;
  // Kasa fit [Kasa1976] of the outer set for a start.
  Eigen::MatrixXd A(outer.size(), 3);
  Eigen::VectorXd b(outer.size());
  for (size_t i = 0; i < outer.size(); ++i) {
    A.row(i) << 2 * outer[i].x(), 2 * outer[i].y(), 1;
    b(i) = outer[i].squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  Eigen::Vector2d c(s(0), s(1));
  double ro = std::sqrt(std::max(1e-9, s(2) + c.squaredNorm()));
  double ri = 0;
  for (const auto& p : inner) ri += (p - c).norm();
  const bool use_inner = inner.size() >= 10;
  ri = use_inner ? ri / inner.size() : 0;
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  double sse = 0;
  int count = 0;
  for (int it = 0; it < 6; ++it) {
    H = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    sse = 0;
    count = 0;
    auto add = [&](const std::vector<Eigen::Vector2d>& pts, double r, int k) {
      for (const auto& p : pts) {
        const Eigen::Vector2d dvec = p - c;
        const double dist = dvec.norm();
        if (dist < 1e-9) continue;
        Eigen::Vector4d J = Eigen::Vector4d::Zero();
        J.head<2>() = -dvec / dist;
        J(k) = -1;
        const double e = dist - r;
        H += J * J.transpose();
        g += J * e;
        sse += e * e;
        ++count;
      }
    };
    add(outer, ro, 2);
    if (use_inner)
      add(inner, ri, 3);
    else
      H(3, 3) = 1;
    const Eigen::Vector4d step = H.ldlt().solve(-g);
    c += step.head<2>();
    ro += step(2);
    ri += step(3);
    if (step.norm() < 1e-6) break;
  }
  *centre = c;
  *r_outer = ro;
  *r_inner = ri;
  const double var = count > 4 ? sse / (count - 4) : 0.0;
  *centre_cov = var * H.inverse().topLeftCorner<2, 2>();
  return std::isfinite(ro) && ro > 0;
}

// RANSAC [Fischler1981] over three-point planes, then least squares on the inliers (twice).
// A plane's inliers are counted over the points' coordinates in three arrays, with
// the arithmetic of n.dot(p) ((nx x + ny y) + nz z), in blocks; the count stops once
// the points left could not lift it above the best plane's, which cannot then change
// the plane chosen.
bool ransacPlane(const std::vector<Eigen::Vector3d>& pts, const ConnectorPoseOptions& o,
                 std::mt19937_64& rng, Plane* plane, std::vector<Eigen::Vector3d>* inliers) {
  if (static_cast<int>(pts.size()) < o.min_plane_inliers) return false;
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  const size_t m = pts.size();
  std::vector<double> xs(m), ys(m), zs(m);
  for (size_t i = 0; i < m; ++i) xs[i] = pts[i].x(), ys[i] = pts[i].y(), zs[i] = pts[i].z();
  const double tol = o.plane_inlier_mm;
  Plane best;
  int best_count = 0;
  for (int it = 0; it < o.plane_ransac_iterations; ++it) {
    const Eigen::Vector3d &p0 = pts[pick(rng)], &p1 = pts[pick(rng)], &p2 = pts[pick(rng)];
    Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    if (n.dot(p0) < 0) n = -n;
    const double d = n.dot(p0);
    const double nx = n.x(), ny = n.y(), nz = n.z();
    const double *x = xs.data(), *y = ys.data(), *z = zs.data();
    int count = 0;
    for (size_t i0 = 0; i0 < m; i0 += 128) {
      const size_t end = std::min(m, i0 + 128);
      // A sum of ones and zeros (exact in doubles), which the compiler vectorises.
      double block = 0;
      for (size_t i = i0; i < end; ++i)
        block += std::fabs(nx * x[i] + ny * y[i] + nz * z[i] - d) < tol ? 1.0 : 0.0;
      count += static_cast<int>(block);
      if (count + static_cast<int>(m - end) <= best_count) break;
    }
    if (count > best_count) {
      best_count = count;
      best = {n, d};
    }
  }
  *plane = best;
  for (int round = 0; round < 2; ++round) {
    inliers->clear();
    for (const auto& p : pts)
      if (std::fabs(plane->n.dot(p) - plane->d) < o.plane_inlier_mm) inliers->push_back(p);
    if (static_cast<int>(inliers->size()) < o.min_plane_inliers) return false;
    *plane = fitPlaneLeastSquares(*inliers);
  }
  return true;
}

}  // namespace

Eigen::Isometry3d canonicalConnectorPose(const Eigen::Isometry3d& T, const ConnectorModel& model) {
  const double sym = model.slotSymmetryDeg() * kPi / 180.0;
  const int n = std::max(1, static_cast<int>(std::lround(2 * kPi / sym)));
  Eigen::Isometry3d best = T;
  double best_x = -2;
  for (int k = 0; k < n; ++k) {
    Eigen::Isometry3d c = T;
    c.linear() =
        T.linear() * Eigen::AngleAxisd(k * sym, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (c.linear()(0, 0) > best_x) {
      best_x = c.linear()(0, 0);
      best = c;
    }
  }
  return best;
}

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PnpSolution {
  bool ok = false;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double rms_px = 0;
  Matrix6d covariance = Matrix6d::Zero();  // (translation mm, rotation rad about the origin)
};

// Gauss-Newton covariance of a pose from its 2D-3D points: (J^T J)^-1 sigma_px^2, the
// pose perturbed as t + dt, exp(dw) R (rotation about the connector origin).
Matrix6d pnpCovariance(const Eigen::Isometry3d& T, const std::vector<Eigen::Vector3d>& object,
                       const PinholeCamera& cam, double sigma_px) {
  Matrix6d H = Matrix6d::Zero();
  for (const Eigen::Vector3d& X : object) {
    const Eigen::Vector3d RX = T.linear() * X;
    Eigen::Matrix<double, 2, 3> Jp;
    cam.project(RX + T.translation(), &Jp);
    Eigen::Matrix<double, 2, 6> J;
    J.leftCols<3>() = Jp;
    Eigen::Matrix3d skew;
    skew << 0, -RX.z(), RX.y(), RX.z(), 0, -RX.x(), -RX.y(), RX.x(), 0;
    J.rightCols<3>() = -Jp * skew;
    H += J.transpose() * J;
  }
  return sigma_px * sigma_px * H.completeOrthogonalDecomposition().pseudoInverse();
}

// Step 0: PnP on the slot points, every cyclic assignment of detected to model slots.
PnpSolution solveSlotPnp(const ConnectorDetection& det, const PinholeCamera& cam,
                         const ConnectorModel& model, const ConnectorPoseOptions& o) {
  PnpSolution out;
  const size_t n_slots = model.slot_angles_deg.size();
  const cv::Mat K = cameraMatrix(cam), D = distCoeffs(cam);
  std::vector<cv::Point2d> image_pts;
  for (size_t i = 0; i < n_slots; ++i) {
    image_pts.emplace_back(det.slot_px[i].x(), det.slot_px[i].y());
    image_pts.emplace_back(det.slot_inner_px[i].x(), det.slot_inner_px[i].y());
  }
  double best_err = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> best_object;
  for (size_t shift = 0; shift < n_slots; ++shift) {
    std::vector<cv::Point3d> object_pts;
    std::vector<Eigen::Vector3d> object;
    for (size_t i = 0; i < n_slots; ++i) {
      const double a = model.slot_angles_deg[(i + shift) % n_slots];
      for (const double r : {model.outerRadiusMm(), model.boreRadiusMm()}) {
        object.push_back(model.frontFacePoint(r, a));
        object_pts.emplace_back(object.back().x(), object.back().y(), object.back().z());
      }
    }
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object_pts, image_pts, K, D, rvec, tvec, false, cv::SOLVEPNP_SQPNP)) continue;
    cv::solvePnPRefineLM(object_pts, image_pts, K, D, rvec, tvec);
    std::vector<cv::Point2d> proj;
    cv::projectPoints(object_pts, rvec, tvec, K, D, proj);
    double err = 0;
    for (size_t i = 0; i < proj.size(); ++i) {
      const cv::Point2d e = proj[i] - image_pts[i];
      err += e.dot(e);
    }
    const Eigen::Isometry3d T = fromRvecTvec(rvec, tvec);
    if (T.translation().z() <= 0 || T.linear()(2, 2) <= 0) continue;  // must face the camera
    if (err < best_err) {
      best_err = err;
      out.T = T;
      best_object = object;
    }
  }
  if (!std::isfinite(best_err)) return out;
  out.ok = true;
  const double n = static_cast<double>(image_pts.size());
  out.rms_px = std::sqrt(best_err / n);
  const double sigma_px = std::max({o.pnp_sigma_floor_px, det.edge_sigma_px,
                                    out.rms_px * std::sqrt(2 * n / std::max(1.0, 2 * n - 6))});
  out.covariance = pnpCovariance(out.T, best_object, cam, sigma_px);
  return out;
}

// Position sigma (norm of the standard deviations) and rotation sigma (worst axis, deg)
// of a (translation mm, rotation rad) covariance, each with its floor in quadrature.
void setSigmas(const Matrix6d& cov, const ConnectorPoseOptions& o, ConnectorPose* pose) {
  const double pos2 = std::max(0.0, cov.topLeftCorner<3, 3>().trace());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov.bottomRightCorner<3, 3>());
  const double rot_deg = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())) * 180.0 / kPi;
  pose->position_sigma_mm = std::sqrt(pos2 + std::pow(o.position_sigma_floor_mm, 2));
  pose->rotation_sigma_deg = std::hypot(rot_deg, o.rotation_sigma_floor_deg);
}

double depthSigmaMm(double z_mm, const ConnectorPoseOptions& o) {
  return o.depth_noise_mm_at_1m * std::pow(z_mm / 1000.0, 2);
}

// Median of (measured depth - the depth the pose predicts) over the pixels whose ray
// meets the pose's front-face plane at a radius in [r0, r1] (connector frame, mm),
// every `step` pixels; *count gets how many pixels had depth. NaN when none.
double medianDepthResidual(const Eigen::Isometry3d& T, const cv::Mat& depth,
                           const PinholeCamera& cam, double r0, double r1, int step, int* count) {
  const Eigen::Vector3d n = T.linear().col(2), t = T.translation();
  const double reach = r1 * cam.K()(0, 0) / std::max(1.0, t.z() - r1) + 2;
  const Eigen::Vector2d c = cam.project(t);
  const cv::Rect box = cv::Rect(cvRound(c.x() - reach), cvRound(c.y() - reach), cvRound(2 * reach),
                                cvRound(2 * reach)) &
                       cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<double> res;
  for (int v = box.y; v < box.y + box.height; v += step) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = box.x; u < box.x + box.width; u += step) {
      const Eigen::Vector3d ray = cam.pixelToRay(Eigen::Vector2d(u, v));
      const double den = n.dot(ray);
      if (den <= 1e-6) continue;
      const Eigen::Vector3d p = ray * (n.dot(t) / den);
      const double r = (p - t).norm();
      if (r < r0 || r > r1 || row[u] == 0) continue;
      res.push_back(row[u] - p.z());
    }
  }
  *count = static_cast<int>(res.size());
  if (res.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(res.begin(), res.begin() + res.size() / 2, res.end());
  return res[res.size() / 2];
}

// Median of (measured depth - z) over the pixels in an image ring of rho0..rho1 px
// round the projection of the point t (camera frame, z = t.z()), every `step` pixels.
double medianDepthAroundPoint(const Eigen::Vector3d& t, const cv::Mat& depth,
                              const PinholeCamera& cam, double rho0, double rho1, int step,
                              int* count) {
  const Eigen::Vector2d c = cam.project(t);
  const cv::Rect box =
      cv::Rect(cvRound(c.x() - rho1), cvRound(c.y() - rho1), cvRound(2 * rho1), cvRound(2 * rho1)) &
      cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<double> res;
  for (int v = box.y; v < box.y + box.height; v += step) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = box.x; u < box.x + box.width; u += step) {
      const double rho = std::hypot(u - c.x(), v - c.y());
      if (rho < rho0 || rho > rho1 || row[u] == 0) continue;
      res.push_back(row[u] - t.z());
    }
  }
  *count = static_cast<int>(res.size());
  if (res.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(res.begin(), res.begin() + res.size() / 2, res.end());
  return res[res.size() / 2];
}

// snprintf of up to three doubles: the format takes %f, %e or %g conversions only (an
// integer count is passed as a double and printed with %.0f).
char* fmt(char* buf, size_t size, const char* f, double a, double b = 0, double c = 0) {
  std::snprintf(buf, size, f, a, b, c);
  return buf;
}

// Step 3 on the front face of T (centre T.translation(), axes T's x and y): the
// model's slot pattern in the grey profile round the circle midway between bore and
// rim, both polarities. Returns the turn about z from T's x axis to the connector's
// and its sigma; when the pattern is not found, `fallback` with the sigma of a turn
// unknown within the slot symmetry (uniform: symmetry / sqrt(12)), *reason says why.
double slotTurn(const cv::Mat& image, const PinholeCamera& cam, const ConnectorModel& model,
                const Eigen::Isometry3d& T, double fallback, double* sigma, ConnectorPose* pose) {
  std::string* reason = &pose->slot_reason;
  const Eigen::Vector3d e1 = T.linear().col(0), e2 = T.linear().col(1);
  const int n = 720;
  const double r0 = model.boreRadiusMm(), r1 = model.outerRadiusMm();
  // The sample points first; only the image region they fall in is converted to grey.
  std::vector<Eigen::Vector2d> uvs;
  uvs.reserve(3 * n);
  double x_lo = 1e9, y_lo = 1e9, x_hi = -1e9, y_hi = -1e9;
  for (int k = 0; k < n; ++k) {
    const double psi = 2 * kPi * k / n;
    const Eigen::Vector3d dir = std::cos(psi) * e1 + std::sin(psi) * e2;
    for (double f : {0.3, 0.5, 0.7}) {
      uvs.push_back(cam.project(T.translation() + (r0 + f * (r1 - r0)) * dir));
      if (!uvs.back().allFinite()) continue;
      x_lo = std::min(x_lo, uvs.back().x()), x_hi = std::max(x_hi, uvs.back().x());
      y_lo = std::min(y_lo, uvs.back().y()), y_hi = std::max(y_hi, uvs.back().y());
    }
  }
  const cv::Rect frame(0, 0, image.cols, image.rows);
  const cv::Rect box =
      x_hi < x_lo ? cv::Rect()
                  : cv::Rect(cv::Point(static_cast<int>(std::floor(std::max(-1.0, x_lo))),
                                       static_cast<int>(std::floor(std::max(-1.0, y_lo)))),
                             cv::Point(static_cast<int>(std::min<double>(image.cols, x_hi)) + 2,
                                       static_cast<int>(std::min<double>(image.rows, y_hi)) + 2)) &
                        frame;
  cv::Mat gray8;
  if (box.area() > 0) {
    if (image.channels() == 3)
      cv::cvtColor(image(box), gray8, cv::COLOR_BGR2GRAY);
    else
      gray8 = image(box);
  }
  auto sample = [&](const Eigen::Vector2d& uv) {
    // Off the image (as the whole image's bounds say): unknown.
    if (!(uv.x() >= 1 && uv.y() >= 1 && uv.x() <= image.cols - 2 && uv.y() <= image.rows - 2))
      return std::numeric_limits<double>::quiet_NaN();
    return gray(gray8, uv.x() - box.x, uv.y() - box.y, /*checked=*/false);
  };
  std::vector<double> profile(n);
  for (int k = 0; k < n; ++k) {
    double s = 0;
    for (int j = 0; j < 3; ++j) s += sample(uvs[3 * k + j]);
    profile[k] = s / 3;
  }
  const double r_mid = 0.5 * (r0 + r1);
  const int half =
      std::max(2, static_cast<int>(std::ceil(0.5 * model.slot_width_mm / r_mid * n / (2 * kPi))));
  std::vector<double> slot_rad;
  for (const double a : model.slot_angles_deg) slot_rad.push_back(a * kPi / 180.0);
  const SlotPattern slots = findSlotPattern(profile, slot_rad, half);
  pose->slot_significance = slots.significance;
  pose->slot_ambiguity = slots.ambiguity;
  if (!slots.found) {
    *reason = slots.reason;
    *sigma = model.slotSymmetryDeg() * kPi / 180.0 / std::sqrt(12.0);
    return fallback;
  }
  reason->clear();
  *sigma = slots.turn_sigma_rad;
  return slots.turn_rad;
}

// Steps 1-3 of the header: the pose from the depth plane, or false with *why.
bool planePose(const ConnectorDetection& det, const cv::Mat& image, const cv::Mat& depth,
               const PinholeCamera& cam, const ConnectorModel& model, const ConnectorPoseOptions& o,
               ConnectorPose* out, Matrix6d* cov, std::string* why) {
  char buf[160];
  const cv::RotatedRect& rim = det.rim_ellipse;
  const cv::RotatedRect& bore = det.bore_ellipse;
  const double a_rim = 0.5 * std::max(rim.size.width, rim.size.height);
  const double a_bore = 0.5 * std::min(bore.size.width, bore.size.height);
  const double shrink = std::max(0.0, 1.0 - 2.0 / a_rim), grow = 1.0 + 2.0 / a_bore;
  std::vector<Eigen::Vector3d> pts;
  const cv::Rect box = rim.boundingRect() & cv::Rect(0, 0, depth.cols, depth.rows);
  const InsideEllipse in_rim(rim, shrink), in_bore(bore, grow);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (row[u] == 0 || !in_rim(u, v) || in_bore(u, v)) continue;
      pts.push_back(row[u] * cam.pixelToRay(Eigen::Vector2d(u, v)));
    }
  }
  std::mt19937_64 rng(o.seed);
  Plane plane;
  std::vector<Eigen::Vector3d> inliers;
  if (static_cast<int>(pts.size()) < o.min_plane_inliers ||
      !ransacPlane(pts, o, rng, &plane, &inliers)) {
    *why = "rim plane: " + std::to_string(pts.size()) + " depth pixels on the rim, " +
           std::to_string(inliers.size()) + " on a plane (need " +
           std::to_string(o.min_plane_inliers) + ")";
    return false;
  }
  // Spread of the points that set the axis, for its uncertainty.
  auto spreadOf = [](const std::vector<Eigen::Vector3d>& p, const Plane& pl) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& q : p) mean += q;
    mean /= static_cast<double>(p.size());
    double s2 = 0, r2 = 0;
    for (const auto& q : p) {
      const double off = pl.n.dot(q) - pl.d;
      r2 += off * off;
      s2 += (q - mean).squaredNorm() - off * off;
    }
    return std::make_pair(std::sqrt(s2 / p.size()), std::sqrt(r2 / p.size()));
  };
  auto [axis_spread, axis_rms] = spreadOf(inliers, plane);
  double axis_count = static_cast<double>(inliers.size());
  if (o.axis_from_tank_face) {
    std::vector<Eigen::Vector3d> ring;
    const double r_in = o.tank_ring_inner, r_out = o.tank_ring_outer;
    const double reach = a_rim * r_out;
    const cv::Rect ring_box = cv::Rect(cvRound(rim.center.x - reach), cvRound(rim.center.y - reach),
                                       cvRound(2 * reach), cvRound(2 * reach)) &
                              cv::Rect(0, 0, depth.cols, depth.rows);
    const InsideEllipse in_inner(rim, r_in), in_outer(rim, r_out);
    for (int v = ring_box.y; v < ring_box.y + ring_box.height; v += 2) {
      const uint16_t* row = depth.ptr<uint16_t>(v);
      for (int u = ring_box.x; u < ring_box.x + ring_box.width; u += 2) {
        if (row[u] == 0 || in_inner(u, v) || !in_outer(u, v)) continue;
        ring.push_back(row[u] * cam.pixelToRay(Eigen::Vector2d(u, v)));
      }
    }
    Plane tank;
    std::vector<Eigen::Vector3d> tank_inliers;
    if (static_cast<int>(ring.size()) >= 4 * o.min_plane_inliers &&
        ransacPlane(ring, o, rng, &tank, &tank_inliers) &&
        static_cast<int>(tank_inliers.size()) >= 4 * o.min_plane_inliers &&
        tank.n.dot(plane.n) > std::cos(o.max_tank_tilt_deg * kPi / 180.0)) {
      double sum = 0;
      for (const auto& p : inliers) sum += tank.n.dot(p);
      std::tie(axis_spread, axis_rms) = spreadOf(tank_inliers, tank);
      // Ring pixels are taken every second pixel: a quarter as many per correlation area.
      axis_count = tank_inliers.size() * 4.0;
      plane.n = tank.n;
      plane.d = sum / inliers.size();
      out->axis_from_tank_face = true;
    }
  }
  double ss = 0;
  for (const auto& p : inliers) ss += std::pow(plane.n.dot(p) - plane.d, 2);
  out->plane_inliers = static_cast<int>(inliers.size());
  out->plane_rms_mm = std::sqrt(ss / inliers.size());

  // 2. Rim and bore edges on the plane; their common centre.
  const PlaneAxes axes(plane);
  const Eigen::Vector3d &e1 = axes.e1, &e2 = axes.e2, &origin = axes.origin;
  auto onPlane = [&](const Eigen::Vector2d& uv) { return axes.onPlane(cam, uv); };
  std::vector<Eigen::Vector2d> outer, inner;
  for (const auto& uv : det.rim_edge_px) outer.push_back(onPlane(uv));
  for (const auto& uv : det.bore_edge_px) inner.push_back(onPlane(uv));
  Eigen::Vector2d c2;
  double ro = 0, ri = 0;
  Eigen::Matrix2d centre_cov;
  if (!fitConcentricCircles(outer, inner, &c2, &ro, &ri, &centre_cov)) {
    *why = "rim plane: too few edge points for the circle fit";
    return false;
  }
  out->rim_radius_mm = ro;
  if (std::fabs(ro / model.outerRadiusMm() - 1) > o.max_radius_error) {
    *why = fmt(buf, sizeof buf, "rim plane: rim radius %.1f mm on the depth plane, model %.1f mm",
               ro, model.outerRadiusMm());
    return false;
  }
  const Eigen::Vector3d centre = origin + c2.x() * e1 + c2.y() * e2;

  // 3. The slots round the circle: the turn about the axis, from e1 (or from the
  // colour pose's x axis on the plane when the slots are not found).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = e1;
  T.linear().col(1) = e2;
  T.linear().col(2) = plane.n;
  T.translation() = centre;
  const Eigen::Vector3d x_pnp = out->T_camera_connector_pnp.linear().col(0);
  const double yaw_pnp = std::atan2(x_pnp.dot(e2), x_pnp.dot(e1));
  double yaw_sigma = 0;
  const double yaw = slotTurn(image, cam, model, T, yaw_pnp, &yaw_sigma, out);
  const Eigen::Vector3d x = std::cos(yaw) * e1 + std::sin(yaw) * e2;
  T.linear().col(0) = x;
  T.linear().col(1) = plane.n.cross(x);
  out->T_camera_connector = canonicalConnectorPose(T, model);

  // Uncertainty: centre in the plane, plane offset along its normal, axis and slot turn.
  const double z = centre.z();
  const double depth_sigma = std::max(out->plane_rms_mm, depthSigmaMm(z, o));
  const double offset_var =
      depth_sigma * depth_sigma * o.depth_correlation_pixels / static_cast<double>(inliers.size());
  const double axis_sigma =
      std::max(axis_rms, depthSigmaMm(z, o)) /
      (std::max(1e-3, axis_spread) * std::sqrt(axis_count / o.depth_correlation_pixels));
  *cov = Matrix6d::Zero();
  Eigen::Matrix<double, 3, 2> E;
  E.col(0) = e1;
  E.col(1) = e2;
  // Edge points that are samples of an estimated ellipse: the centre is off as a whole.
  const double coarse_mm = det.edge_sigma_px * z / cam.K()(0, 0);
  if (det.edge_sigma_px > 0)
    centre_cov = Eigen::Matrix2d::Identity() * coarse_mm * coarse_mm;
  else
    centre_cov *= o.edge_correlation_points;
  cov->topLeftCorner<3, 3>() =
      E * centre_cov * E.transpose() + offset_var * plane.n * plane.n.transpose();
  cov->bottomRightCorner<3, 3>() = axis_sigma * axis_sigma * (E * E.transpose()) +
                                   yaw_sigma * yaw_sigma * plane.n * plane.n.transpose();
  return true;
}

// The valid depth values (mm) inside the detection's rim ellipse grown by `scale`.
std::vector<double> validDepthInsideRim(const ConnectorDetection& det, const cv::Mat& depth,
                                        double scale) {
  cv::RotatedRect grown = det.rim_ellipse;
  grown.size.width *= static_cast<float>(scale);
  grown.size.height *= static_cast<float>(scale);
  std::vector<double> z;
  const cv::Rect box = grown.boundingRect() & cv::Rect(0, 0, depth.cols, depth.rows);
  const InsideEllipse inside(det.rim_ellipse, scale);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u)
      if (row[u] > 0 && inside(u, v)) z.push_back(row[u]);
  }
  return z;
}

// Candidate distances of the front face under a coarse detection: the valid depth
// inside its rim ellipse, lower quartile then median (the face is the nearest surface
// there, the bore lies behind it); the median only when it differs by 3 %. Empty with
// fewer than min_scale_pixels depth pixels.
std::vector<double> faceDistanceCandidates(const ConnectorDetection& det, const cv::Mat& depth,
                                           const ConnectorPoseOptions& o) {
  std::vector<double> z = validDepthInsideRim(det, depth, 1.0);
  if (static_cast<int>(z.size()) < o.min_scale_pixels) return {};
  std::sort(z.begin(), z.end());
  std::vector<double> out = {z[z.size() / 4]};
  const double median = z[z.size() / 2];
  if (std::fabs(median - out[0]) > 0.03 * median) out.push_back(median);
  return out;
}

// The nearest surface under a coarse detection: the 3rd percentile of the valid depth
// (mm) within 1.2 of its rim ellipse (the connector's face stands in front of the tank;
// the percentile skips flying pixels). NaN with fewer than min_scale_pixels.
double nearestDepthUnder(const ConnectorDetection& det, const cv::Mat& depth,
                         const ConnectorPoseOptions& o) {
  std::vector<double> z = validDepthInsideRim(det, depth, 1.2);
  if (static_cast<int>(z.size()) < o.min_scale_pixels)
    return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(z.begin(), z.begin() + z.size() * 3 / 100, z.end());
  return z[z.size() * 3 / 100];
}

// The detection's slots are in image-angle order, a cyclic shift of the model's: the
// shift whose slot-minus-model angles agree best gives them in model order.
std::vector<double> slotAnglesInModelOrder(const ConnectorDetection& det,
                                           const ConnectorModel& model) {
  const size_t m = model.slot_angles_deg.size();
  std::vector<double> hint;
  double best_agreement = -1;
  for (size_t shift = 0; shift < m && det.slot_angle_rad.size() == m; ++shift) {
    double sx = 0, sy = 0;
    for (size_t k = 0; k < m; ++k) {
      const double d = det.slot_angle_rad[(k + shift) % m] - model.slot_angles_deg[k] * kPi / 180;
      sx += std::cos(d);
      sy += std::sin(d);
    }
    if (std::hypot(sx, sy) > best_agreement + 1e-9) {
      best_agreement = std::hypot(sx, sy);
      hint.clear();
      for (size_t k = 0; k < m; ++k) hint.push_back(det.slot_angle_rad[(k + shift) % m]);
    }
  }
  return hint;
}

// A coarse detection's colour edges re-sought at the rim size a face distance z
// implies: the coarse ellipse scaled to the major semi-axis f R / z (a tilt shortens
// the minor axis only) and refined by the colour edge search (vision/connector_detector.h,
// either polarity), the detection's slots as the hint. False when the refinement fails
// or its rim's major semi-axis differs from f R / z by more than max_radius_error.
bool reseedCoarseAt(double z, const ConnectorDetection& det, const cv::Mat& image,
                    const PinholeCamera& cam, const ConnectorModel& model,
                    const ConnectorPoseOptions& o, ConnectorDetection* out) {
  const cv::RotatedRect& rim = det.rim_ellipse;
  const double a_rim = 0.5 * std::max(rim.size.width, rim.size.height);
  if (!(a_rim > 2)) return false;
  const double a_expected = cam.K()(0, 0) * model.outerRadiusMm() / z;
  cv::RotatedRect seed = rim;
  seed.size.width = static_cast<float>(seed.size.width * a_expected / a_rim);
  seed.size.height = static_cast<float>(seed.size.height * a_expected / a_rim);
  ConnectorDetection r =
      refineConnectorDetection(image, model, seed, slotAnglesInModelOrder(det, model));
  if (!r.detected || r.slot_px.size() != model.slot_angles_deg.size()) return false;
  const double a = 0.5 * std::max(r.rim_ellipse.size.width, r.rim_ellipse.size.height);
  if (std::fabs(a / a_expected - 1) > o.max_radius_error) return false;
  *out = std::move(r);
  return true;
}

// The rim found in the depth alone near a coarse detection, at face distance z: the
// depth pixels within 1.4 expected rim radii of its centre and within R + 10 mm of z,
// a RANSAC plane of them (the face); the face pixels with a neighbour off the face are
// its boundary, cast onto the plane; split at the mean of the model's radii about the
// coarse centre, they give one circle centre shared by the rim and the bore
// (fitConcentricCircles, trimmed at 3 rms twice). Refused (false) when the fitted rim or
// bore radius differs from the model's by more than max_radius_error or the rim
// boundary covers less than half of 36 angle sectors. The detection: the model's rim
// and bore circles about that centre on that plane, projected (edge points sampled on
// them), the coarse slots' image angles on them, and edge_sigma_px the centre's
// 1-sigma (the fit's covariance with edge_correlation_points, and half a depth pixel
// for the boundary's pixel grid and edge holes, in quadrature) in pixels.
bool depthCircleAt(double z, const ConnectorDetection& det, const cv::Mat& depth,
                   const PinholeCamera& cam, const ConnectorModel& model,
                   const ConnectorPoseOptions& o, ConnectorDetection* out) {
  const double f = cam.K()(0, 0);
  const double R = model.outerRadiusMm(), Rb = model.boreRadiusMm();
  const double reach = 1.4 * f * R / z;
  const Eigen::Vector2d c0 = det.center_px;
  const int u0 = std::max(0, static_cast<int>(c0.x() - reach));
  const int u1 = std::min(depth.cols - 1, static_cast<int>(c0.x() + reach));
  const int v0 = std::max(0, static_cast<int>(c0.y() - reach));
  const int v1 = std::min(depth.rows - 1, static_cast<int>(c0.y() + reach));
  if (u1 - u0 < 4 || v1 - v0 < 4) return false;
  // 1. Face candidates and their plane.
  const int w = u1 - u0 + 1, h = v1 - v0 + 1;
  std::vector<Eigen::Vector3d> pts;
  std::vector<int> index_of(static_cast<size_t>(w * h), -1);
  // hypot(du, dv) > reach, decided from du^2 + dv^2 away from reach^2 (hypot itself
  // where the two could disagree).
  const double reach2_lo = reach * reach * (1 - 1e-9), reach2_hi = reach * reach * (1 + 1e-9);
  auto beyond = [&](double du, double dv) {
    const double r2 = du * du + dv * dv;
    if (r2 < reach2_lo) return false;
    if (r2 > reach2_hi) return true;
    return std::hypot(du, dv) > reach;
  };
  for (int v = v0; v <= v1; ++v) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = u0; u <= u1; ++u) {
      if (row[u] == 0 || row[u] < z - 3.0 || row[u] > z + R + 3.0 || beyond(u - c0.x(), v - c0.y()))
        continue;
      index_of[static_cast<size_t>((v - v0) * w + (u - u0))] = static_cast<int>(pts.size());
      pts.push_back(row[u] * cam.pixelToRay(Eigen::Vector2d(u, v)));
    }
  }
  std::mt19937_64 rng(o.seed);
  Plane plane;
  std::vector<Eigen::Vector3d> inliers;
  // The face is the nearest plane: one that leaves the nearest points off (the tank
  // behind) gives way to the plane of the points it leaves.
  std::vector<Eigen::Vector3d> left;
  const std::vector<Eigen::Vector3d>* rest = &pts;
  for (int round = 0; round < 2; ++round) {
    if (!ransacPlane(*rest, o, rng, &plane, &inliers)) return false;
    std::vector<double> iz;
    for (const auto& p : inliers) iz.push_back(p.z());
    std::nth_element(iz.begin(), iz.begin() + iz.size() / 20, iz.end());
    if (iz[iz.size() / 20] <= z + 5.0) break;
    if (round == 1) return false;
    for (const auto& p : *rest)
      if (std::fabs(plane.n.dot(p) - plane.d) >= o.plane_inlier_mm) left.push_back(p);
    rest = &left;
  }
  auto onFace = [&](int u, int v) {
    if (u < u0 || u > u1 || v < v0 || v > v1) return false;
    const int i = index_of[static_cast<size_t>((v - v0) * w + (u - u0))];
    return i >= 0 &&
           std::fabs(plane.n.dot(pts[static_cast<size_t>(i)]) - plane.d) < o.plane_inlier_mm;
  };
  // 2. The face's boundary on the plane.
  const PlaneAxes axes(plane);
  const Eigen::Vector3d &e1 = axes.e1, &e2 = axes.e2, &origin = axes.origin;
  auto onPlane = [&](const Eigen::Vector2d& uv) { return axes.onPlane(cam, uv); };
  std::vector<Eigen::Vector2d> boundary;
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u)
      if (onFace(u, v) &&
          (!onFace(u - 1, v) || !onFace(u + 1, v) || !onFace(u, v - 1) || !onFace(u, v + 1)))
        boundary.push_back(onPlane(Eigen::Vector2d(u, v)));
  // 3. The centre: RANSAC over three-point circles of about the rim's or the bore's
  // radius, scored by the boundary points on either circle about their centre; then
  // concentric circles, the points split about the current centre and trimmed.
  if (boundary.size() < 20) return false;
  Eigen::Vector2d centre = onPlane(c0);
  {
    const double tol = std::max(1.0, 1.5 * z / f);
    std::uniform_int_distribution<size_t> pick(0, boundary.size() - 1);
    size_t best = 0;
    for (int it = 0; it < 300; ++it) {
      const Eigen::Vector2d &a = boundary[pick(rng)], &b = boundary[pick(rng)],
                            &c = boundary[pick(rng)];
      const double den =
          2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
      if (std::fabs(den) < 1e-9) continue;
      const Eigen::Vector2d q(
          (a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) +
           c.squaredNorm() * (a.y() - b.y())) /
              den,
          (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) +
           c.squaredNorm() * (b.x() - a.x())) /
              den);
      const double r = (a - q).norm();
      if (std::fabs(r / R - 1) > 0.12 && std::fabs(r / Rb - 1) > 0.12) continue;
      if ((q - onPlane(c0)).norm() > 0.5 * R) continue;
      // Counted in blocks; stopped once the points left could not beat the best.
      size_t n = 0;
      for (size_t i = 0; i < boundary.size();) {
        const size_t end = std::min(boundary.size(), i + 64);
        for (; i < end; ++i) {
          const double d = (boundary[i] - q).norm();
          n += std::fabs(d - R) < tol || std::fabs(d - Rb) < tol;
        }
        if (n + (boundary.size() - i) <= best) break;
      }
      if (n > best) best = n, centre = q;
    }
    if (best < 20) return false;
  }
  double ro = R, ri = Rb, rms = 0.5 * (R - Rb);
  Eigen::Matrix2d centre_cov = Eigen::Matrix2d::Zero();
  std::vector<Eigen::Vector2d> outer, inner;
  for (int round = 0; round < 3; ++round) {
    outer.clear();
    inner.clear();
    const double tol = round == 0 ? std::max(1.0, 1.5 * z / f) : std::max(1.0, 3 * rms);
    for (const auto& p : boundary) {
      const double r = (p - centre).norm();
      if (std::fabs(r - ro) < tol)
        outer.push_back(p);
      else if (std::fabs(r - ri) < tol)
        inner.push_back(p);
    }
    if (!fitConcentricCircles(outer, inner, &centre, &ro, &ri, &centre_cov)) return false;
    double ss = 0;
    for (const auto& p : outer) ss += std::pow((p - centre).norm() - ro, 2);
    for (const auto& p : inner) ss += std::pow((p - centre).norm() - ri, 2);
    rms = std::sqrt(ss / std::max<size_t>(1, outer.size() + inner.size()));
  }
  if (std::fabs(ro / R - 1) > o.max_radius_error) return false;
  if (inner.size() >= 10 && std::fabs(ri / Rb - 1) > o.max_radius_error) return false;
  std::vector<bool> sector(36, false);
  for (const auto& p : outer) {
    const double a = std::atan2(p.y() - centre.y(), p.x() - centre.x());
    sector[std::min<size_t>(35, static_cast<size_t>((a + kPi) / (2 * kPi) * 36))] = true;
  }
  if (std::count(sector.begin(), sector.end(), true) < 18) return false;
  // 4. The detection: the model's circles about that centre, projected.
  const Eigen::Vector3d C = origin + centre.x() * e1 + centre.y() * e2;
  auto ellipseOf = [&](double r, std::vector<Eigen::Vector2d>* samples) {
    std::vector<cv::Point2f> ring;
    for (int k = 0; k < 90; ++k) {
      const double t = 2 * kPi * k / 90;
      const Eigen::Vector2d uv = cam.project(C + r * (std::cos(t) * e1 + std::sin(t) * e2));
      samples->push_back(uv);
      ring.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    return cv::fitEllipse(ring);
  };
  ConnectorDetection d;
  d.detected = true;
  d.rim_ellipse = ellipseOf(R, &d.rim_edge_px);
  d.bore_ellipse = ellipseOf(Rb, &d.bore_edge_px);
  d.center_px = cam.project(C);
  auto rayToEllipse = [&](const cv::RotatedRect& e, double phi) {
    const double t = e.angle * kPi / 180.0;
    const Eigen::Vector2d ax(std::cos(t), std::sin(t)), ay(-std::sin(t), std::cos(t));
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
    const double A = 0.5 * e.size.width, B = 0.5 * e.size.height;
    const Eigen::Vector2d ec(e.center.x, e.center.y);
    const double cu = u.dot(ax), su = u.dot(ay);
    return Eigen::Vector2d(ec + u / std::sqrt(cu * cu / (A * A) + su * su / (B * B)));
  };
  for (const double phi : det.slot_angle_rad) {
    d.slot_px.push_back(rayToEllipse(d.rim_ellipse, phi));
    d.slot_inner_px.push_back(rayToEllipse(d.bore_ellipse, phi));
    d.slot_angle_rad.push_back(phi);
  }
  d.slots_found = false;
  d.score = det.score;
  const double pixel_mm = z / f;
  // A boundary that is not quite a circle (holes in the face's depth along it) moves
  // the centre by about its residual rms, more the less of the circle it covers.
  const double sectors = static_cast<double>(std::count(sector.begin(), sector.end(), true));
  const double shape_mm = rms * 36.0 / sectors;
  const double var = centre_cov.trace() * o.edge_correlation_points + std::pow(0.5 * pixel_mm, 2) +
                     shape_mm * shape_mm;
  d.edge_sigma_px = std::sqrt(var) / pixel_mm;
  *out = std::move(d);
  return true;
}

// The slot turn on a colour pose's face: the pose turned about its axis, and the
// rotation covariance about the axis replaced by the turn's variance.
void applySlotTurn(const cv::Mat& image, const PinholeCamera& cam, const ConnectorModel& model,
                   const ConnectorPoseOptions& o, ConnectorPose* pose, Matrix6d* cov) {
  (void)o;
  double sigma = 0;
  Eigen::Isometry3d& T = pose->T_camera_connector;
  const double turn = slotTurn(image, cam, model, T, 0.0, &sigma, pose);
  T.linear() = T.linear() * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T = canonicalConnectorPose(T, model);
  const Eigen::Vector3d a = T.linear().col(2);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - a * a.transpose();
  cov->bottomRightCorner<3, 3>() =
      P * cov->bottomRightCorner<3, 3>() * P + sigma * sigma * a * a.transpose();
  cov->topRightCorner<3, 3>() = cov->topRightCorner<3, 3>() * P;
  cov->bottomLeftCorner<3, 3>() = cov->topRightCorner<3, 3>().transpose();
}

}  // namespace

std::string ConnectorPoseOptions::validate() const {
  if (plane_ransac_iterations < 1) return "plane_ransac_iterations: expected >= 1";
  if (!(plane_inlier_mm > 0)) return "plane_inlier_mm: expected > 0";
  if (min_plane_inliers < 3) return "min_plane_inliers: expected >= 3";
  if (!(max_radius_error > 0 && max_radius_error < 1))
    return "max_radius_error: expected in (0, 1)";
  if (!(tank_ring_inner > 1 && tank_ring_outer > tank_ring_inner))
    return "tank_ring_inner, tank_ring_outer: expected 1 < inner < outer";
  if (!(max_tank_tilt_deg > 0 && max_tank_tilt_deg < 90))
    return "max_tank_tilt_deg: expected in (0, 90)";
  if (min_scale_pixels < 1) return "min_scale_pixels: expected >= 1";
  if (!(scale_tolerance_mm >= 0)) return "scale_tolerance_mm: expected >= 0";
  if (!(scale_tolerance >= 0)) return "scale_tolerance: expected >= 0";
  if (min_surround_pixels < 1) return "min_surround_pixels: expected >= 1";
  if (!(min_bore_depth >= 0)) return "min_bore_depth: expected >= 0";
  if (!(pnp_sigma_floor_px > 0)) return "pnp_sigma_floor_px: expected > 0";
  if (!(depth_noise_mm_at_1m > 0)) return "depth_noise_mm_at_1m: expected > 0";
  if (!(depth_correlation_pixels >= 1)) return "depth_correlation_pixels: expected >= 1";
  if (!(edge_correlation_points >= 1)) return "edge_correlation_points: expected >= 1";
  if (!(position_sigma_floor_mm >= 0)) return "position_sigma_floor_mm: expected >= 0";
  if (!(rotation_sigma_floor_deg >= 0)) return "rotation_sigma_floor_deg: expected >= 0";
  return "";
}

ConnectorPose estimateConnectorPose(const ConnectorDetection& detection, const cv::Mat& image,
                                    const cv::Mat& depth, const PinholeCamera& cam,
                                    const ConnectorModel& model, const ConnectorPoseOptions& o) {
  throwIfInvalid(o.validate(), "connector pose options");
  ConnectorPose out;
  const size_t n_slots = model.slot_angles_deg.size();
  if (!detection.detected || detection.slot_px.size() != n_slots) {
    out.reason = "no connector detected";
    return out;
  }
  // A coarse detection: its rim found in the depth, then its colour edges re-sought at
  // that size; the colour edges when they agree, else the depth's rim.
  ConnectorDetection redone;
  if (o.use_depth && o.reseed_coarse_with_depth && !depth.empty() && detection.edge_sigma_px > 0) {
    ConnectorDetection from_depth;
    const double z_near = nearestDepthUnder(detection, depth, o);
    const bool circle = std::isfinite(z_near) &&
                        depthCircleAt(z_near, detection, depth, cam, model, o, &from_depth);
    std::vector<double> zs;
    if (circle) {
      zs.push_back(
          cam.K()(0, 0) * model.outerRadiusMm() /
          (0.5 * std::max(from_depth.rim_ellipse.size.width, from_depth.rim_ellipse.size.height)));
    } else {
      zs = faceDistanceCandidates(detection, depth, o);
    }
    for (const double z : zs) {
      const ConnectorDetection& seed = circle ? from_depth : detection;
      if (!reseedCoarseAt(z, seed, image, cam, model, o, &redone)) continue;
      // With a depth rim, the colour rim's centre must agree with it.
      if (circle && (redone.center_px - from_depth.center_px).norm() >
                        std::max(2.0, 3 * from_depth.edge_sigma_px))
        continue;
      out.edges = "reseeded";
      break;
    }
    if (out.edges.empty() && circle) {
      redone = std::move(from_depth);
      out.edges = "depth";
    }
  }
  const ConnectorDetection& det = out.edges.empty() ? detection : redone;
  if (out.edges.empty()) out.edges = detection.edge_sigma_px > 0 ? "coarse" : "detector";
  const PnpSolution pnp = solveSlotPnp(det, cam, model, o);
  if (!pnp.ok) {
    out.reason = "no pose facing the camera fits the slot points";
    return out;
  }
  out.valid = true;
  out.reprojection_rms_px = pnp.rms_px;
  out.T_camera_connector_pnp = canonicalConnectorPose(pnp.T, model);
  out.T_camera_connector = out.T_camera_connector_pnp;
  // The canonical pose turns the frame about z: the covariance (translation, rotation
  // about camera axes) is unchanged by it.
  Matrix6d cov = pnp.covariance;
  auto report = [&](const Matrix6d& c) {
    // A bore is a hole: depth inside it on the face plane is a flat ring, not a connector.
    if (!depth.empty() && o.use_depth) {
      int bore_count = 0;
      const double r_in = 0.8 * model.boreRadiusMm();
      const double behind =
          medianDepthResidual(out.T_camera_connector, depth, cam, 0.0, r_in, 1, &bore_count);
      out.bore_depth_mm = behind;
      if (bore_count >= o.min_scale_pixels && behind < o.min_bore_depth * model.slot_depth_mm) {
        char text[160];
        std::snprintf(text, sizeof text,
                      "the bore is only %.1f mm behind the face (%d px; a hole of at least %.1f "
                      "mm expected)",
                      behind, bore_count, o.min_bore_depth * model.slot_depth_mm);
        out.reason = text;
        return out;
      }
    }
    out.detected = true;
    setSigmas(c, o, &out);
    return out;
  };
  if (!o.use_depth || depth.empty()) {
    out.depth_reason = o.use_depth ? "no depth image" : "depth not used (options)";
    applySlotTurn(image, cam, model, o, &out, &cov);
    if (!out.slot_reason.empty()) {
      out.reason = "colour only and the slots not found (" + out.slot_reason + ")";
      return out;
    }
    return report(cov);
  }

  std::string why;
  {
    ConnectorPose fused = out;
    Matrix6d fused_cov;
    if (planePose(det, image, depth, cam, model, o, &fused, &fused_cov, &why)) {
      fused.depth_used = true;
      fused.depth_mode = out.edges == "depth" ? "circle" : "plane";
      out = fused;
      return report(fused_cov);
    }
    out.plane_inliers = fused.plane_inliers;
    out.rim_radius_mm = fused.rim_radius_mm;
  }

  // The colour-only pose against the depth: its front face, then the surface round it.
  char buf[200];
  const Eigen::Isometry3d& T = out.T_camera_connector_pnp;
  const double z = T.translation().z();
  const double tol = std::max(o.scale_tolerance_mm, o.scale_tolerance * z);
  const double margin = 1.5 + z / cam.K()(0, 0);  // mm: a pixel and the edge blur
  int rim_count = 0;
  const double rim_res = medianDepthResidual(T, depth, cam, model.boreRadiusMm() + margin,
                                             model.outerRadiusMm() - margin, 1, &rim_count);
  out.scale_pixels = rim_count;
  if (rim_count >= o.min_scale_pixels) {
    out.depth_minus_pose_mm = rim_res;
    if (std::fabs(rim_res) > tol) {
      out.reason =
          fmt(buf, sizeof buf,
              "colour-only pose at z %.1f mm but the depth on its rim is %.1f mm (%.0f px)", z,
              z + rim_res, rim_count);
      out.depth_reason = why;
      return out;
    }
    // Agreement: the depth's distance along the pose's ray, then the slots on its face.
    const double s = (z + rim_res) / z;
    out.T_camera_connector.translation() = T.translation() * s;
    applySlotTurn(image, cam, model, o, &out, &cov);
    out.depth_used = true;
    out.depth_mode = "scale";
    out.depth_reason = why;
    const Eigen::Vector3d u = T.translation().normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u * u.transpose();
    const double dz = depthSigmaMm(z, o) * std::sqrt(o.depth_correlation_pixels / rim_count);
    const double along = dz / std::max(1e-6, u.z());
    cov.topLeftCorner<3, 3>() =
        P * cov.topLeftCorner<3, 3>() * P.transpose() + along * along * u * u.transpose();
    cov.topRightCorner<3, 3>() = P * cov.topRightCorner<3, 3>();
    cov.bottomLeftCorner<3, 3>() = cov.topRightCorner<3, 3>().transpose();
    return report(cov);
  }
  // The surround in the image (a steeply tilted wrong pose meets its own plane far out).
  int ring_count = 0;
  const double rim_px = cam.K()(0, 0) * model.outerRadiusMm() / z;
  const double ring_res = medianDepthAroundPoint(
      T.translation(), depth, cam, o.tank_ring_inner * rim_px,
      std::max(o.tank_ring_outer * rim_px, o.tank_ring_inner * rim_px + 4), 2, &ring_count);
  out.depth_reason = why + "; " + std::to_string(rim_count) + " depth pixels on the pose's rim, " +
                     std::to_string(ring_count) + " round it";
  if (ring_count * 4 >= o.min_surround_pixels) {
    if (ring_res < -tol) {
      out.reason = fmt(buf, sizeof buf,
                       "colour-only pose at z %.1f mm lies %.1f mm behind the surface round it", z,
                       -ring_res);
      return out;
    }
    if (ring_res > model.height_mm + tol) {
      out.reason = fmt(buf, sizeof buf,
                       "colour-only pose at z %.1f mm stands %.1f mm in front of the surface round "
                       "it (connector height %.1f mm)",
                       z, ring_res, model.height_mm);
      return out;
    }
  }
  applySlotTurn(image, cam, model, o, &out, &cov);
  return report(cov);
}

}  // namespace vdock
