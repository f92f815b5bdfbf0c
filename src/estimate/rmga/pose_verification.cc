#include "estimate/rmga/pose_verification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "estimate/rmga/pose_levenberg_marquardt.h"
#include "estimate/rmga/sphere_contrast.h"
#include "estimate/rmga/sphere_image_centre.h"
#include "estimate/rmga/sphere_rim.h"

namespace vdock {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Upper quantile z of the standard normal (P(Z > z) = p), Acklam's rational approximation
// refined by one Halley step (relative error < 1e-9).
double normalUpperQuantile(double p) {
  const double q = 1.0 - p;
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  double x;
  if (q > 1 - 0.02425) {
    const double t = std::sqrt(-2 * std::log(1 - q));
    x = -(((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) /
        ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1);
  } else if (q < 0.02425) {
    const double t = std::sqrt(-2 * std::log(q));
    x = (((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) /
        ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1);
  } else {
    const double t = q - 0.5, r = t * t;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * t /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - q;
  const double u = e * std::sqrt(2 * kPi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

// Chi-square quantile with k degrees of freedom exceeded with probability p
// (Wilson-Hilferty; within 1 % of the exact value for k >= 3 and p >= 1e-4).
double chiSquareUpperQuantile(int k, double p) {
  const double z = normalUpperQuantile(p);
  const double h = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - h + z * std::sqrt(h), 3);
}

// Step 1: where the pose puts every sphere's image, and which views are expected.
std::vector<SphereViewEvidence> predictViews(const StereoRig& rig, const MarkerModel& model,
                                             const Eigen::Isometry3d& T,
                                             const VerificationOptions& o) {
  const int n = static_cast<int>(model.spheres.size());
  std::vector<SphereViewEvidence> views;
  std::vector<bool> projected;
  for (int s = 0; s < n; ++s)
    for (bool right : {false, true}) {
      SphereViewEvidence v;
      v.sphere = s;
      v.right = right;
      Eigen::Vector3d c;
      const bool ok = sphereImageCentreInView(rig, model.spheres[s], T, right, &v.predicted, &c);
      if (ok) {
        const PinholeCamera& cam = right ? rig.right : rig.left;
        const double r = model.spheres[s].radius_mm;
        v.radius_px = cam.fx() * r / std::sqrt(std::max(c.squaredNorm() - r * r, 1e-9));
        v.expected = cam.inImage(v.predicted, (1.0 + o.margin_radii) * v.radius_px);
        // Cut by a border: located on the rim's visible arc if it can be, never required.
        v.partial = !v.expected && o.partial_views &&
                    cam.inImage(v.predicted, o.partial_margin_radii * v.radius_px);
      }
      projected.push_back(ok);
      views.push_back(v);
    }
  // A disc overlapping another sphere's disc in the same view is not fully visible.
  for (size_t i = 0; i < views.size(); ++i)
    for (size_t k = 0; k < views.size(); ++k)
      if (i != k && views[i].right == views[k].right && projected[i] && projected[k] &&
          (views[i].predicted - views[k].predicted).norm() <
              (1.0 + o.margin_radii) * (views[i].radius_px + views[k].radius_px))
        views[i].expected = views[i].partial = false;
  return views;
}

}  // namespace

bool layoutIdentifiesByPlace(const MarkerModel& model, const std::vector<bool>& anchored) {
  const int n = static_cast<int>(model.spheres.size());
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  double min_radius = std::numeric_limits<double>::infinity();
  for (const auto& sp : model.spheres) min_radius = std::min(min_radius, sp.radius_mm);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& sp : model.spheres) mean += sp.center_mm / n;
  while (std::next_permutation(perm.begin(), perm.end())) {
    bool keeps = true;
    for (int i = 0; i < n; ++i) keeps &= !anchored[i] || perm[i] == i;
    if (!keeps) continue;
    // Best rotation of the layout onto its permutation (both centred on the same mean).
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i)
      H += (model.spheres[i].center_mm - mean) *
           (model.spheres[perm[i]].center_mm - mean).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
    double worst = 0.0;
    for (int i = 0; i < n; ++i)
      worst = std::max(worst, (R * (model.spheres[i].center_mm - mean) -
                               (model.spheres[perm[i]].center_mm - mean))
                                  .norm());
    if (worst < 2.0 * min_radius) return false;
  }
  return true;
}

namespace {

// Step 2: each expected view looked for by its contrast near the prediction.
void locateViews(const MarkerModel& model, const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                 const VerificationOptions& o, std::vector<SphereViewEvidence>* views) {
  for (SphereViewEvidence& v : *views) {
    if (!v.expected && !v.partial) continue;
    SphereContrast c;
    Eigen::Vector2d uv;
    const ColorClass& cls = model.colors[model.spheres[v.sphere].color];
    const cv::Mat& image = v.right ? right_bgr : left_bgr;
    // The rim around the prediction, when it can be followed, places the sphere free of
    // its surroundings' pull on the contrast's maximum; the contrast is then measured
    // there. (Followed from the contrast's maximum instead, it converges on the true rim
    // less often: that maximum lies up to a radius off on both image sources.) Else the
    // contrast's maximum within reach of the prediction.
    std::vector<std::pair<Eigen::Vector2d, double>> avoid;
    for (const SphereViewEvidence& w : *views)
      if (w.right == v.right && w.sphere != v.sphere && w.radius_px > 0.0)
        avoid.push_back({w.predicted, 1.3 * w.radius_px + 2.0});
    RimCircle rim;
    if (o.rim_centres && fitRimCircle(image, v.predicted, v.radius_px, avoid, &rim) &&
        measureSphereContrast(image, rim.centre, v.radius_px, cls, &c)) {
      v.by_rim = true;
      uv = rim.centre;
      v.rim_sigma_px = rim.sigma_px;
      v.rim_radius_px = rim.radius_px;
    } else if (v.partial || !locateSphereByContrast(image, v.predicted, v.radius_px, cls,
                                                    o.reach_radii * v.radius_px, &uv, &c)) {
      continue;
    }
    v.found = uv;
    v.significance = c.significance();
    v.colour = c.colour;
    v.clipped = c.clipped;
    // Its colour: the class's own, and more its own than any other class's (identity,
    // whatever the camera's colour rendering), on the evidence that carries most of it.
    // What another class claims of the light's colour, for a clipped LED's identity by
    // place: the halo's where there is one, else inside minus ring (a white core against
    // its ring: the ring's complement, which no class of a coloured glow claims).
    const Eigen::Vector3d& claim = c.has_halo ? c.halo_bgr : c.difference_bgr;
    for (size_t k = 0; k < model.colors.size(); ++k)
      if (static_cast<int>(k) != model.spheres[v.sphere].color) {
        v.other_colour =
            std::max(v.other_colour, contrastColourMembership(model.colors[k], c.evidence));
        v.other_claim = std::max(v.other_claim, contrastColourMembership(model.colors[k], claim));
      }
    v.identified = v.colour >= o.min_colour && v.other_colour <= v.colour;
    v.located = v.significance >= o.min_significance && v.identified;
    // A sphere whose rim was followed but that is darker than its surroundings (a passive
    // sphere before the bright box) is identified by its chromaticity instead.
    if (!v.located && v.by_rim && !c.clipped) {
      const double chroma = contrastColourMembership(cls, c.chromaticity_bgr);
      bool own = chroma >= o.min_colour;
      for (size_t k = 0; k < model.colors.size() && own; ++k)
        if (static_cast<int>(k) != model.spheres[v.sphere].color &&
            contrastColourMembership(model.colors[k], c.chromaticity_bgr) > chroma)
          own = false;
      if (own && c.chromaSignificance() >= o.min_significance) {
        v.located = v.identified = v.by_chromaticity = true;
        v.colour = chroma;
        v.significance = c.chromaSignificance();
      }
    }
    // The measurement's own error: the rim fit's standard error, or the pixel noise
    // around the sphere over its contrast.
    const double own_px =
        v.by_rim ? v.rim_sigma_px
                 : o.centre_sigma_noise_gain * v.radius_px / std::max(v.significance, 1.0);
    const double per_radius = v.by_rim ? o.rim_sigma_per_radius : o.centre_sigma_per_radius;
    v.sigma_px = std::sqrt(std::pow(o.centre_sigma_floor_px, 2) +
                           std::pow(per_radius * v.radius_px, 2) + own_px * own_px);
  }
  // A clipped LED without a halo has no colour left: its rim, bright and of the
  // predicted size, identifies it by its place when another sphere is identified by its
  // colour, the layout tells the others apart by their places
  // (layoutIdentifiesByPlace), and no other class claims its colour.
  if (!o.clipped_by_place) return;
  const int n = static_cast<int>(model.spheres.size());
  std::vector<bool> by_colour(n, false);
  for (const SphereViewEvidence& v : *views)
    if (v.located) by_colour[v.sphere] = true;
  if (std::count(by_colour.begin(), by_colour.end(), true) == 0 ||
      !layoutIdentifiesByPlace(model, by_colour))
    return;
  for (SphereViewEvidence& v : *views)
    if (!v.located && v.by_rim && v.clipped && v.significance >= o.min_significance &&
        v.other_claim < o.min_colour)
      v.located = v.identified = v.by_place = true;
}

// Normalised residuals (predicted minus located, over sigma) of the located views at P.
bool normalisedResiduals(const StereoRig& rig, const MarkerModel& model,
                         const std::vector<const SphereViewEvidence*>& used,
                         const Eigen::Isometry3d& P, Eigen::VectorXd* r) {
  r->resize(2 * static_cast<Eigen::Index>(used.size()));
  for (size_t i = 0; i < used.size(); ++i) {
    Eigen::Vector2d uv;
    Eigen::Vector3d c;
    if (!sphereImageCentreInView(rig, model.spheres[used[i]->sphere], P, used[i]->right, &uv, &c))
      return false;
    r->segment<2>(2 * static_cast<Eigen::Index>(i)) = (uv - used[i]->found) / used[i]->sigma_px;
  }
  return true;
}

// Step 3's test on the residuals at one pose: chi^2 and the largest normalised residual.
struct ResidualTest {
  bool evaluated = false, passed = false;
  double chi2 = 0.0, worst = 0.0, rms_px = 0.0;
  size_t worst_index = 0;
};

ResidualTest testResiduals(const StereoRig& rig, const MarkerModel& model,
                           const std::vector<const SphereViewEvidence*>& used,
                           const Eigen::Isometry3d& P, double chi2_limit, double max_residual) {
  ResidualTest t;
  Eigen::VectorXd r;
  if (!normalisedResiduals(rig, model, used, P, &r)) return t;
  t.evaluated = true;
  t.chi2 = r.squaredNorm();
  double sum_px = 0.0;
  for (size_t i = 0; i < used.size(); ++i) {
    const double z = r.segment<2>(2 * static_cast<Eigen::Index>(i)).norm();
    sum_px += std::pow(z * used[i]->sigma_px, 2);
    if (z > t.worst) t.worst = z, t.worst_index = i;
  }
  t.rms_px = std::sqrt(sum_px / static_cast<double>(used.size()));
  t.passed = t.chi2 <= chi2_limit && t.worst <= max_residual;
  return t;
}

// Step 4: the covariance of P from the residuals' Jacobian in (origin mm, rotation about
// the origin rad), scaled by chi^2 / dof when the residuals are larger than modelled.
bool poseCovariance(const StereoRig& rig, const MarkerModel& model,
                    const std::vector<const SphereViewEvidence*>& used, const Eigen::Isometry3d& P,
                    double chi2, int dof, Matrix6d* cov) {
  Eigen::VectorXd r0;
  if (!normalisedResiduals(rig, model, used, P, &r0)) return false;
  Eigen::MatrixXd J(r0.size(), 6);
  for (int k = 0; k < 6; ++k) {
    const double h = k < 3 ? 1e-3 : 1e-6;
    Eigen::Isometry3d Q = P;
    if (k < 3) {
      Q.translation()[k] += h;
    } else {
      Q.linear() =
          Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k - 3)).toRotationMatrix() * P.linear();
    }
    Eigen::VectorXd rk;
    if (!normalisedResiduals(rig, model, used, Q, &rk)) return false;
    J.col(k) = (rk - r0) / h;
  }
  const Matrix6d H = J.transpose() * J;
  Eigen::LDLT<Matrix6d> ldlt(H);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  *cov = ldlt.solve(Matrix6d::Identity());
  if (!cov->allFinite() || (cov->diagonal().array() <= 0).any()) return false;
  if (dof > 0) *cov *= std::max(1.0, chi2 / dof);
  return true;
}

std::string viewName(const MarkerModel& model, const SphereViewEvidence& v) {
  return model.colors[model.spheres[v.sphere].color].name + " sphere in the " +
         (v.right ? "right" : "left") + " image";
}

}  // namespace

std::string VerificationOptions::validate() const {
  if (!(margin_radii >= 0 && margin_radii <= 2)) return "margin_radii: expected 0..2";
  if (!(reach_radii > 0 && reach_radii <= 3)) return "reach_radii: expected (0, 3]";
  if (!(min_significance > 0)) return "min_significance: expected > 0";
  if (!(min_colour >= 0 && min_colour <= 1)) return "min_colour: expected 0..1";
  if (!(centre_sigma_floor_px > 0)) return "centre_sigma_floor_px: expected > 0";
  if (!(centre_sigma_per_radius >= 0)) return "centre_sigma_per_radius: expected >= 0";
  if (!(rim_sigma_per_radius >= 0)) return "rim_sigma_per_radius: expected >= 0";
  if (!(partial_margin_radii >= 0.7 && partial_margin_radii <= 1.0))
    return "partial_margin_radii: expected 0.7..1";
  if (!(centre_sigma_noise_gain >= 0)) return "centre_sigma_noise_gain: expected >= 0";
  if (!(max_normalised_residual > 0)) return "max_normalised_residual: expected > 0";
  if (!(chi2_false_alarm > 0 && chi2_false_alarm < 0.5))
    return "chi2_false_alarm: expected (0, 0.5)";
  if (min_spheres < 3) return "min_spheres: expected >= 3";
  if (!(max_position_sigma_mm > 0)) return "max_position_sigma_mm: expected > 0";
  if (min_stereo_spheres < 1 || min_stereo_spheres > min_spheres)
    return "min_stereo_spheres: expected 1..min_spheres";
  if (!(max_correction_mm > 0)) return "max_correction_mm: expected > 0";
  if (!(max_correction_deg > 0)) return "max_correction_deg: expected > 0";
  return "";
}

VerificationResult verifyMarkerPose(const StereoRig& rig, const MarkerModel& model,
                                    const Eigen::Isometry3d& T, const cv::Mat& left_bgr,
                                    const cv::Mat& right_bgr, const VerificationOptions& o) {
  VerificationResult out;
  out.T_left_marker = T;
  out.views = predictViews(rig, model, T, o);
  locateViews(model, left_bgr, right_bgr, o, &out.views);

  // Test 1: every expected view located.
  for (const SphereViewEvidence& v : out.views)
    if (v.expected && !v.located) {
      std::ostringstream why;
      why << "the " << viewName(model, v) << " is not where the pose puts it (contrast "
          << std::fixed;
      why.precision(1);
      why << v.significance << " sigma, colour " << v.colour
          << (v.located || v.identified ? "" : ", not its class's") << ")";
      out.reason = why.str();
      return out;
    }
  // Test 2: enough spheres, enough of them in both views.
  const int n = static_cast<int>(model.spheres.size());
  std::vector<const SphereViewEvidence*> used;
  int spheres = 0, stereo = 0;
  for (int s = 0; s < n; ++s) {
    const int k = out.views[2 * s].located + out.views[2 * s + 1].located;
    spheres += k > 0;
    stereo += k == 2;
    for (int v = 0; v < 2; ++v)
      if (out.views[2 * s + v].located) used.push_back(&out.views[2 * s + v]);
  }
  if (spheres < o.min_spheres || stereo < o.min_stereo_spheres) {
    out.reason = std::to_string(spheres) + " spheres located (" + std::to_string(stereo) +
                 " in both views); the pose needs " + std::to_string(o.min_spheres) + " (" +
                 std::to_string(o.min_stereo_spheres) + ")";
    return out;
  }
  // Test 3: the located centres fit one pose P (Levenberg-Marquardt from the given pose).
  out.dof = 2 * static_cast<int>(used.size()) - 6;
  const double chi2_limit = chiSquareUpperQuantile(out.dof, o.chi2_false_alarm);
  Eigen::Isometry3d P = T;
  {
    Eigen::VectorXd r;
    if (normalisedResiduals(rig, model, used, P, &r)) {
      const auto residuals = [&](const Eigen::Isometry3d& Q, Eigen::VectorXd* rq) {
        return normalisedResiduals(rig, model, used, Q, rq);
      };
      const auto solve = [](const Matrix6d& H, const Vector6d& g, double lambda) {
        Matrix6d A = H;
        A.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
        return Vector6d(-A.ldlt().solve(g));
      };
      levenbergMarquardtPose(residuals, solve, 30, &P, &r);
    }
  }
  const ResidualTest at = testResiduals(rig, model, used, P, chi2_limit, o.max_normalised_residual);
  if (!at.passed) {
    std::ostringstream why;
    why << std::fixed;
    why.precision(1);
    if (!at.evaluated)
      why << "the located spheres fit no pose in front of both cameras";
    else
      why << "the located spheres fit no single pose: chi2 " << at.chi2 << " > " << chi2_limit
          << " (" << out.dof << " dof) or the " << viewName(model, *used[at.worst_index]) << " "
          << at.worst << " sigma off (rms " << at.rms_px << " px)";
    out.reason = why.str();
    return out;
  }
  out.fitted = true;
  out.P_left_marker = P;
  // Step 4: P's uncertainty, which the reported pose carries.
  if (!poseCovariance(rig, model, used, P, at.chi2, out.dof, &out.covariance)) {
    out.reason = "the located spheres leave the pose undetermined";
    return out;
  }
  // Test 5: the given pose (the refined estimate, more precise than the centres) lies
  // within P's uncertainty: 3 position sigmas and max_correction_mm.
  const double p_sigma = std::sqrt(out.covariance.topLeftCorner<3, 3>().trace());
  const double moved = (P.translation() - T.translation()).norm();
  if (moved > std::min(o.max_correction_mm, 3.0 * p_sigma)) {
    std::ostringstream why;
    why << std::fixed;
    why.precision(1);
    why << "the located spheres fit a pose " << moved << " mm from the estimate (3 sigma "
        << 3.0 * p_sigma << " mm)";
    out.reason = why.str();
    return out;
  }
  // ... and within 3 of P's rotation sigmas (the root of the rotation block's trace) and
  // max_correction_deg of P's attitude: located centres that fit P while the estimate is
  // turned away from it (a flat marker's tilt ambiguity) refuse the estimate.
  const double r_sigma_deg =
      std::sqrt(out.covariance.bottomRightCorner<3, 3>().trace()) * 180.0 / kPi;
  const double turned_deg =
      Eigen::AngleAxisd(T.linear() * P.linear().transpose()).angle() * 180.0 / kPi;
  if (turned_deg > std::min(o.max_correction_deg, 3.0 * r_sigma_deg)) {
    std::ostringstream why;
    why << std::fixed;
    why.precision(1);
    why << "the located spheres fit a pose turned " << turned_deg
        << " deg from the estimate (3 sigma " << 3.0 * r_sigma_deg << " deg)";
    out.reason = why.str();
    return out;
  }
  out.chi2 = at.chi2;
  out.rms_px = at.rms_px;
  out.position_sigma_mm = p_sigma;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(out.covariance.bottomRightCorner<3, 3>());
  out.rotation_sigma_deg = std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0)) * 180.0 / kPi;
  // Test 6: a pose the images leave this uncertain is not a detection.
  if (out.position_sigma_mm > o.max_position_sigma_mm) {
    std::ostringstream why;
    why << std::fixed;
    why.precision(1);
    why << "the located spheres determine the position only to " << out.position_sigma_mm
        << " mm (1 sigma; at most " << o.max_position_sigma_mm << ")";
    out.reason = why.str();
    return out;
  }
  out.verified = true;
  return out;
}

}  // namespace vdock
