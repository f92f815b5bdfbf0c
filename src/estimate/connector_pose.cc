#include "estimate/connector_pose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/dark_notches.h"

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
double gray(const cv::Mat& img, double x, double y) {
  if (x < 1 || y < 1 || x > img.cols - 2 || y > img.rows - 2)
    return std::numeric_limits<double>::quiet_NaN();
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int yy, int xx) { return static_cast<double>(img.at<uint8_t>(yy, xx)); };
  return (at(y0, x0) * (1 - fx) + at(y0, x0 + 1) * fx) * (1 - fy) +
         (at(y0 + 1, x0) * (1 - fx) + at(y0 + 1, x0 + 1) * fx) * fy;
}

// Inside the ellipse scaled by `scale` about its centre.
bool insideEllipse(const cv::RotatedRect& r, double scale, double u, double v) {
  const double t = r.angle * kPi / 180.0;
  const double dx = u - r.center.x, dy = v - r.center.y;
  const double qx = std::cos(t) * dx + std::sin(t) * dy;
  const double qy = -std::sin(t) * dx + std::cos(t) * dy;
  const double a = 0.5 * r.size.width * scale, b = 0.5 * r.size.height * scale;
  return qx * qx / (a * a) + qy * qy / (b * b) < 1.0;
}

// Circle fit in the plane (2D points): common centre, one radius per point set.
bool fitConcentricCircles(const std::vector<Eigen::Vector2d>& outer,
                          const std::vector<Eigen::Vector2d>& inner, Eigen::Vector2d* centre,
                          double* r_outer, double* r_inner) {
  if (outer.size() < 10) return false;
  // Kasa fit of the outer set for a start.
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
  for (int it = 0; it < 6; ++it) {
    Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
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
  return std::isfinite(ro) && ro > 0;
}

// RANSAC over three-point planes, then least squares on the inliers (twice).
bool ransacPlane(const std::vector<Eigen::Vector3d>& pts, const ConnectorPoseOptions& o,
                 std::mt19937_64& rng, Plane* plane, std::vector<Eigen::Vector3d>* inliers) {
  if (static_cast<int>(pts.size()) < o.min_plane_inliers) return false;
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  Plane best;
  int best_count = 0;
  for (int it = 0; it < o.plane_ransac_iterations; ++it) {
    const Eigen::Vector3d &p0 = pts[pick(rng)], &p1 = pts[pick(rng)], &p2 = pts[pick(rng)];
    Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    if (n.dot(p0) < 0) n = -n;
    const double d = n.dot(p0);
    int count = 0;
    for (const auto& p : pts) count += std::fabs(n.dot(p) - d) < o.plane_inlier_mm;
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

ConnectorPose estimateConnectorPose(const ConnectorDetection& det, const cv::Mat& image,
                                    const cv::Mat& depth, const PinholeCamera& cam,
                                    const ConnectorModel& model, const ConnectorPoseOptions& o) {
  ConnectorPose out;
  const size_t n_slots = model.slot_angles_deg.size();
  if (!det.detected || det.slot_px.size() != n_slots) return out;

  // PnP on the slot points, every cyclic assignment.
  const cv::Mat K = cameraMatrix(cam), D = distCoeffs(cam);
  std::vector<cv::Point2d> image_pts;
  for (size_t i = 0; i < n_slots; ++i) {
    image_pts.emplace_back(det.slot_px[i].x(), det.slot_px[i].y());
    image_pts.emplace_back(det.slot_inner_px[i].x(), det.slot_inner_px[i].y());
  }
  double best_err = 1e300;
  for (size_t shift = 0; shift < n_slots; ++shift) {
    std::vector<cv::Point3d> object_pts;
    for (size_t i = 0; i < n_slots; ++i) {
      const double a = model.slot_angles_deg[(i + shift) % n_slots];
      const Eigen::Vector3d po = model.frontFacePoint(model.outerRadiusMm(), a);
      const Eigen::Vector3d pi = model.frontFacePoint(model.boreRadiusMm(), a);
      object_pts.emplace_back(po.x(), po.y(), po.z());
      object_pts.emplace_back(pi.x(), pi.y(), pi.z());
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
      out.T_camera_connector_pnp = T;
    }
  }
  if (best_err == 1e300) return out;
  out.valid = true;
  out.reprojection_rms_px = std::sqrt(best_err / image_pts.size());
  out.T_camera_connector_pnp = canonicalConnectorPose(out.T_camera_connector_pnp, model);
  out.T_camera_connector = out.T_camera_connector_pnp;
  if (!o.use_depth || depth.empty()) return out;

  // 1. The front-face plane from the depth pixels on the rim.
  const cv::RotatedRect& rim = det.rim_ellipse;
  const cv::RotatedRect& bore = det.bore_ellipse;
  const double a_rim = 0.5 * std::max(rim.size.width, rim.size.height);
  const double a_bore = 0.5 * std::min(bore.size.width, bore.size.height);
  const double shrink = std::max(0.0, 1.0 - 2.0 / a_rim), grow = 1.0 + 2.0 / a_bore;
  std::vector<Eigen::Vector3d> pts;
  const cv::Rect box = rim.boundingRect() & cv::Rect(0, 0, depth.cols, depth.rows);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (row[u] == 0 || !insideEllipse(rim, shrink, u, v) || insideEllipse(bore, grow, u, v))
        continue;
      pts.push_back(row[u] * cam.pixelToRay(Eigen::Vector2d(u, v)));
    }
  }
  if (static_cast<int>(pts.size()) < o.min_plane_inliers) return out;
  std::mt19937_64 rng(o.seed);
  Plane plane;
  std::vector<Eigen::Vector3d> inliers;
  if (!ransacPlane(pts, o, rng, &plane, &inliers)) return out;
  // The tank face round the connector is parallel to its front face and far larger:
  // when it is there, it gives the axis, and the rim only the distance along it.
  if (o.axis_from_tank_face) {
    std::vector<Eigen::Vector3d> ring;
    const double r_in = o.tank_ring_inner, r_out = o.tank_ring_outer;
    const double reach = 0.5 * std::max(rim.size.width, rim.size.height) * r_out;
    const cv::Rect ring_box = cv::Rect(cvRound(rim.center.x - reach), cvRound(rim.center.y - reach),
                                       cvRound(2 * reach), cvRound(2 * reach)) &
                              cv::Rect(0, 0, depth.cols, depth.rows);
    for (int v = ring_box.y; v < ring_box.y + ring_box.height; v += 2) {
      const uint16_t* row = depth.ptr<uint16_t>(v);
      for (int u = ring_box.x; u < ring_box.x + ring_box.width; u += 2) {
        if (row[u] == 0 || insideEllipse(rim, r_in, u, v) || !insideEllipse(rim, r_out, u, v))
          continue;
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
      plane.n = tank.n;
      plane.d = sum / inliers.size();
      out.axis_from_tank_face = true;
    }
  }
  double ss = 0;
  for (const auto& p : inliers) ss += std::pow(plane.n.dot(p) - plane.d, 2);
  out.plane_inliers = static_cast<int>(inliers.size());
  out.plane_rms_mm = std::sqrt(ss / inliers.size());

  // 2. Rim and bore edges on the plane; their common centre.
  const Eigen::Vector3d ref =
      std::fabs(plane.n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (ref - ref.dot(plane.n) * plane.n).normalized();
  const Eigen::Vector3d e2 = plane.n.cross(e1);
  const Eigen::Vector3d origin = plane.d * plane.n;
  auto onPlane = [&](const Eigen::Vector2d& uv) {
    const Eigen::Vector3d r = cam.pixelToRay(uv);
    const Eigen::Vector3d p = r * (plane.d / plane.n.dot(r)) - origin;
    return Eigen::Vector2d(p.dot(e1), p.dot(e2));
  };
  std::vector<Eigen::Vector2d> outer, inner;
  for (const auto& uv : det.rim_edge_px) outer.push_back(onPlane(uv));
  for (const auto& uv : det.bore_edge_px) inner.push_back(onPlane(uv));
  Eigen::Vector2d c2;
  double ro = 0, ri = 0;
  if (!fitConcentricCircles(outer, inner, &c2, &ro, &ri)) return out;
  out.rim_radius_mm = ro;
  if (std::fabs(ro / model.outerRadiusMm() - 1) > o.max_radius_error) return out;
  const Eigen::Vector3d centre = origin + c2.x() * e1 + c2.y() * e2;

  // 3. Slots round the circle midway between bore and rim.
  cv::Mat gray8;
  if (image.channels() == 3)
    cv::cvtColor(image, gray8, cv::COLOR_BGR2GRAY);
  else
    gray8 = image;
  const int n = 720;
  std::vector<double> profile(n);
  const double r0 = model.boreRadiusMm(), r1 = model.outerRadiusMm();
  for (int k = 0; k < n; ++k) {
    const double psi = 2 * kPi * k / n;
    const Eigen::Vector3d dir = std::cos(psi) * e1 + std::sin(psi) * e2;
    double s = 0;
    for (double f : {0.3, 0.5, 0.7}) {
      const Eigen::Vector3d p = centre + (r0 + f * (r1 - r0)) * dir;
      const Eigen::Vector2d uv = cam.project(p);
      s += gray(gray8, uv.x(), uv.y());
    }
    profile[k] = s / 3;
  }
  const double r_mid = 0.5 * (r0 + r1);
  const int half =
      std::max(2, static_cast<int>(std::ceil(0.5 * model.slot_width_mm / r_mid * n / (2 * kPi))));
  const std::vector<DarkNotch> notches = findDarkNotches(profile, static_cast<int>(n_slots), half);
  if (notches.size() != n_slots) return out;
  std::vector<double> psi;
  for (const auto& notch : notches) psi.push_back(2 * kPi * notch.index / n);
  std::sort(psi.begin(), psi.end());
  double best_res = 1e300, yaw = 0;
  for (size_t shift = 0; shift < n_slots; ++shift) {
    double sx = 0, sy = 0;
    for (size_t i = 0; i < n_slots; ++i) {
      const double diff = psi[i] - model.slot_angles_deg[(i + shift) % n_slots] * kPi / 180.0;
      sx += std::cos(diff);
      sy += std::sin(diff);
    }
    const double mean = std::atan2(sy, sx);
    double res = 0;
    for (size_t i = 0; i < n_slots; ++i) {
      const double diff = psi[i] - model.slot_angles_deg[(i + shift) % n_slots] * kPi / 180.0;
      res += std::pow(std::remainder(diff - mean, 2 * kPi), 2);
    }
    if (res < best_res) {
      best_res = res;
      yaw = mean;
    }
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d x = std::cos(yaw) * e1 + std::sin(yaw) * e2;
  T.linear().col(0) = x;
  T.linear().col(1) = plane.n.cross(x);
  T.linear().col(2) = plane.n;
  T.translation() = centre;
  out.T_camera_connector = canonicalConnectorPose(T, model);
  out.depth_used = true;
  return out;
}

}  // namespace vdock
