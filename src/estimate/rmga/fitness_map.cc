#include "estimate/rmga/fitness_map.h"

#include <cmath>
#include <stdexcept>

#include "core/error.h"
#include "estimate/rmga/sphere_axis_rotation.h"
#include "geometry/se3.h"

namespace vdock {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string sphereName(const MarkerModel& model, int s) {
  return model.colors[model.spheres[s].color].name;
}

// A sphere named by colour (its first sphere of that colour) or by 0-based index; -1 if none.
int sphereIndex(const MarkerModel& model, const std::string& name) {
  const int n = static_cast<int>(model.spheres.size());
  for (int s = 0; s < n; ++s)
    if (sphereName(model, s) == name) return s;
  if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos &&
      name.size() < 6) {
    const int s = std::stoi(name);
    if (s < n) return s;
  }
  return -1;
}

int eulerIndex(PoseAxis::Kind kind) {
  return kind == PoseAxis::Kind::kYaw ? 0 : (kind == PoseAxis::Kind::kPitch ? 1 : 2);
}

double wrapDeg(double deg) {
  double w = std::fmod(deg + 180.0, 360.0);
  if (w <= 0) w += 360.0;
  return w - 180.0;
}

// The spec's pose builder with the centre's Euler angles and sphere centres computed once.
class GridPoseBuilder {
 public:
  GridPoseBuilder(const FitnessMapSpec& spec, const MarkerModel& model)
      : spec_(spec), model_(model) {
    for (const PoseAxis& a : spec.axes)
      euler_ = euler_ || (a.isAngle() && a.kind != PoseAxis::Kind::kTurn);
    if (euler_) ypr0_ = yawPitchRoll(spec.T_centre.linear());
  }

  Eigen::Isometry3d pose(double du, double dv) const {
    Eigen::Vector3d dt = Eigen::Vector3d::Zero(), dypr = Eigen::Vector3d::Zero();
    const PoseAxis* turn_axis = nullptr;
    double turn_deg = 0.0;
    const double d[2] = {du, dv};
    for (int k = 0; k < 2; ++k) {
      const PoseAxis& a = spec_.axes[k];
      switch (a.kind) {
        case PoseAxis::Kind::kX:
          dt.x() += d[k];
          break;
        case PoseAxis::Kind::kY:
          dt.y() += d[k];
          break;
        case PoseAxis::Kind::kZ:
          dt.z() += d[k];
          break;
        case PoseAxis::Kind::kYaw:
          dypr[0] += d[k];
          break;
        case PoseAxis::Kind::kPitch:
          dypr[1] += d[k];
          break;
        case PoseAxis::Kind::kRoll:
          dypr[2] += d[k];
          break;
        case PoseAxis::Kind::kTurn:
          turn_axis = &a;
          turn_deg = d[k];
          break;
      }
    }
    Eigen::Isometry3d T = spec_.T_centre;
    if (euler_) {
      const Eigen::Vector3d ypr = ypr0_ + dypr * kDeg;
      T.linear() = rotationFromYawPitchRoll(ypr[0], ypr[1], ypr[2]);
    }
    if (turn_axis != nullptr && turn_deg != 0.0) {
      const Eigen::Vector3d ca = T * model_.spheres[turn_axis->sphere_a].center_mm;
      const Eigen::Vector3d cb = T * model_.spheres[turn_axis->sphere_b].center_mm;
      T = turnedAboutAxis(T, ca, (cb - ca).normalized(), turn_deg * kDeg);
    }
    T.translation() += dt;
    return T;
  }

 private:
  const FitnessMapSpec& spec_;
  const MarkerModel& model_;
  bool euler_ = false;
  Eigen::Vector3d ypr0_ = Eigen::Vector3d::Zero();
};

}  // namespace

std::string PoseAxis::columnName() const {
  if (kind == Kind::kTurn) {
    std::string n = name;
    for (char& c : n)
      if (c == '-') c = '_';
    return "turn_" + n + "_deg";
  }
  return name + "_" + unit();
}

std::string PoseAxis::label() const {
  if (kind == Kind::kTurn) return "turn about " + name + " [deg]";
  return name + " [" + unit() + "]";
}

PoseAxis parsePoseAxis(const std::string& text, const MarkerModel& model,
                       const std::string& source) {
  static const std::pair<const char*, PoseAxis::Kind> kNamed[] = {
      {"x", PoseAxis::Kind::kX},         {"y", PoseAxis::Kind::kY},
      {"z", PoseAxis::Kind::kZ},         {"yaw", PoseAxis::Kind::kYaw},
      {"pitch", PoseAxis::Kind::kPitch}, {"roll", PoseAxis::Kind::kRoll}};
  PoseAxis axis;
  axis.name = text;
  for (const auto& [name, kind] : kNamed)
    if (text == name) {
      axis.kind = kind;
      return axis;
    }
  std::string spheres;
  for (int s = 0; s < static_cast<int>(model.spheres.size()); ++s)
    spheres += (s ? ", " : "") + sphereName(model, s);
  const std::string accepted =
      "expected x, y, z (mm), yaw, pitch, roll (deg) or two spheres A-B for the turn about "
      "the axis through them (the marker's spheres: " +
      spheres + "; or 0-based indices), got '" + text + "'";
  const size_t dash = text.find('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 >= text.size())
    throw InputError(source, "", accepted);
  const int a = sphereIndex(model, text.substr(0, dash));
  const int b = sphereIndex(model, text.substr(dash + 1));
  if (a < 0 || b < 0) throw InputError(source, "", accepted);
  if (a == b) throw InputError(source, "", "'" + text + "' names the same sphere twice");
  if ((model.spheres[a].center_mm - model.spheres[b].center_mm).norm() < 1e-6)
    throw InputError(source, "", "'" + text + "': the two spheres' centres coincide");
  axis.kind = PoseAxis::Kind::kTurn;
  axis.sphere_a = a;
  axis.sphere_b = b;
  axis.name = sphereName(model, a) + "-" + sphereName(model, b);
  return axis;
}

std::array<PoseAxis, 2> parsePoseAxisPair(const std::string& text, const MarkerModel& model,
                                          const std::string& source) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw InputError(source, "",
                     "expected two axes separated by a comma (e.g. x,y), got '" + text + "'");
  const std::array<PoseAxis, 2> axes = {parsePoseAxis(text.substr(0, comma), model, source),
                                        parsePoseAxis(text.substr(comma + 1), model, source)};
  if (axes[0] == axes[1])
    throw InputError(source, "", "the two axes must differ, got '" + text + "'");
  return axes;
}

double poseCoordinate(const PoseAxis& axis, const MarkerModel& model,
                      const Eigen::Isometry3d& T_centre, const Eigen::Isometry3d& T) {
  switch (axis.kind) {
    case PoseAxis::Kind::kX:
      return T.translation().x();
    case PoseAxis::Kind::kY:
      return T.translation().y();
    case PoseAxis::Kind::kZ:
      return T.translation().z();
    case PoseAxis::Kind::kYaw:
    case PoseAxis::Kind::kPitch:
    case PoseAxis::Kind::kRoll: {
      const int k =
          axis.kind == PoseAxis::Kind::kYaw ? 0 : (axis.kind == PoseAxis::Kind::kPitch ? 1 : 2);
      const double c = yawPitchRoll(T_centre.linear())[k] / kDeg;
      const double t = yawPitchRoll(T.linear())[k] / kDeg;
      return c + wrapDeg(t - c);
    }
    case PoseAxis::Kind::kTurn: {
      const Eigen::Vector3d n = (T_centre.linear() * (model.spheres[axis.sphere_b].center_mm -
                                                      model.spheres[axis.sphere_a].center_mm))
                                    .normalized();
      Eigen::Quaterniond q(Eigen::Matrix3d(T.linear() * T_centre.linear().transpose()));
      const double twist = 2.0 * std::atan2(q.vec().dot(n), q.w()) / kDeg;
      return wrapDeg(twist);
    }
  }
  return 0.0;
}

namespace {

// An Euler angle e and a turn about the sphere axis d (marker frame): the grid's rotations
// are R = R_e A(theta, d) (the turn about R_e d, conjugated), so R_T A(-theta, d) must have
// the centre's other two angles. theta is the turn that makes it closest (a whole turn in
// 1 degree steps, then golden-section search around the best); the angle is then read off.
Eigen::Vector2d eulerAndTurnCoordinates(const FitnessMapSpec& spec, const MarkerModel& model,
                                        int k_euler, int k_turn, const Eigen::Isometry3d& T) {
  const PoseAxis& turn = spec.axes[k_turn];
  const int e = eulerIndex(spec.axes[k_euler].kind);
  const Eigen::Vector3d ypr0 = yawPitchRoll(spec.T_centre.linear());
  const Eigen::Vector3d d =
      (model.spheres[turn.sphere_b].center_mm - model.spheres[turn.sphere_a].center_mm)
          .normalized();
  const Eigen::Matrix3d R_T = T.linear();
  const auto untwisted = [&](double theta_deg) {
    return Eigen::Matrix3d(R_T * Eigen::AngleAxisd(-theta_deg * kDeg, d).toRotationMatrix());
  };
  const auto offPlane = [&](double theta_deg) {
    const Eigen::Matrix3d M = untwisted(theta_deg);
    Eigen::Vector3d ypr = ypr0;
    ypr[e] = yawPitchRoll(M)[e];
    // Squared Frobenius distance (smooth at 0, unlike the angle's acos).
    return (M - rotationFromYawPitchRoll(ypr[0], ypr[1], ypr[2])).squaredNorm();
  };
  // Where the turn's axis is the Euler angle's own (the red-green axis and roll at a pose
  // facing the camera) every turn fits: the smallest one is taken.
  double best_err = INFINITY;
  for (int deg = -179; deg <= 180; ++deg) best_err = std::min(best_err, offPlane(deg));
  double best = 180.0;
  for (int deg = -179; deg <= 180; ++deg)
    if (offPlane(deg) <= best_err + 1e-9 && std::abs(deg) < std::abs(best)) best = deg;
  double lo = best - 1.0, hi = best + 1.0;
  if (offPlane(best) < 1e-20) lo = hi = best;  // exact already (and so where every turn fits)
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60 && hi > lo; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (offPlane(a) < offPlane(b))
      hi = b;
    else
      lo = a;
  }
  const double theta = wrapDeg(0.5 * (lo + hi));
  const double c = ypr0[e] / kDeg;
  Eigen::Vector2d out;
  out[k_turn] = theta;
  out[k_euler] = c + wrapDeg(yawPitchRoll(untwisted(theta))[e] / kDeg - c);
  return out;
}

}  // namespace

Eigen::Vector2d fitnessMapCoordinates(const FitnessMapSpec& spec, const MarkerModel& model,
                                      const Eigen::Isometry3d& T) {
  Eigen::Vector2d c;
  for (int k = 0; k < 2; ++k) c[k] = poseCoordinate(spec.axes[k], model, spec.T_centre, T);
  const int kt = spec.axes[0].kind == PoseAxis::Kind::kTurn
                     ? 0
                     : (spec.axes[1].kind == PoseAxis::Kind::kTurn ? 1 : -1);
  if (kt < 0) return c;
  const int ko = 1 - kt;
  if (spec.axes[ko].isAngle()) return eulerAndTurnCoordinates(spec, model, ko, kt, T);
  // A turn and a translation: the grid's rotation is the centre's turned about the axis
  // (so the twist is exact), and the translation offset is T's origin less the turned
  // centre's (the turn moves the origin unless it lies on the sphere axis).
  const Eigen::Isometry3d turned =
      fitnessMapPose(spec, model, kt == 0 ? c[0] : 0.0, kt == 1 ? c[1] : 0.0);
  const PoseAxis::Kind kind = spec.axes[ko].kind;
  const int i = kind == PoseAxis::Kind::kX ? 0 : (kind == PoseAxis::Kind::kY ? 1 : 2);
  c[ko] = spec.T_centre.translation()[i] + (T.translation() - turned.translation())[i];
  return c;
}

int FitnessMapSpec::count(int k) const {
  return 2 * static_cast<int>(std::floor(half_range[k] / step[k] + 1e-9)) + 1;
}

bool FitnessMapSpec::isValid(const MarkerModel& model, std::string* field,
                             std::string* error) const {
  const auto fail = [&](const char* f, const std::string& e) {
    if (field) *field = f;
    if (error) *error = e;
    return false;
  };
  if (axes[0] == axes[1]) return fail("axes", "the two axes must differ");
  for (const PoseAxis& a : axes)
    if (a.kind == PoseAxis::Kind::kTurn &&
        (a.sphere_a < 0 || a.sphere_b < 0 || a.sphere_a == a.sphere_b ||
         a.sphere_a >= static_cast<int>(model.spheres.size()) ||
         a.sphere_b >= static_cast<int>(model.spheres.size())))
      return fail("axes", "the turn about " + a.name + " names spheres the marker does not have");
  for (int k = 0; k < 2; ++k) {
    const std::string which = " of " + axes[k].name + " (" + axes[k].unit() + ")";
    if (!(std::isfinite(half_range[k]) && half_range[k] > 0))
      return fail("half_range", "the half range" + which + " must be a number > 0");
    if (!(std::isfinite(step[k]) && step[k] > 0))
      return fail("step", "the step" + which + " must be a number > 0");
    if (step[k] > 2 * half_range[k])
      return fail("step",
                  "the step" + which + " is larger than the whole range (twice the half range)");
    if (half_range[k] / step[k] > (kMaxValuesPerAxis - 1) / 2 + 1e-9)
      return fail("step", "the step" + which + " gives more than " +
                              std::to_string(kMaxValuesPerAxis) + " values on the axis");
  }
  if (!isValidPose(T_centre, 1e-6)) return fail("T_centre", "not a rigid transform");
  return true;
}

Eigen::Isometry3d fitnessMapPose(const FitnessMapSpec& spec, const MarkerModel& model, double du,
                                 double dv) {
  return GridPoseBuilder(spec, model).pose(du, dv);
}

FitnessMap computeFitnessMap(const MarkerFitness& fitness, const FitnessMapSpec& spec) {
  const MarkerModel& model = fitness.model();
  std::string field, error;
  if (!spec.isValid(model, &field, &error))
    throw std::invalid_argument("computeFitnessMap: " + field + ": " + error);
  FitnessMap map;
  map.spec = spec;
  for (int k = 0; k < 2; ++k) {
    std::vector<double>& d = k == 0 ? map.du : map.dv;
    std::vector<double>& c = k == 0 ? map.u : map.v;
    const int half = spec.count(k) / 2;
    const PoseAxis& axis = spec.axes[k];
    const double centre = axis.kind == PoseAxis::Kind::kTurn
                              ? 0.0
                              : poseCoordinate(axis, model, spec.T_centre, spec.T_centre);
    for (int i = -half; i <= half; ++i) {
      d.push_back(i * spec.step[k]);
      c.push_back(centre + i * spec.step[k]);
    }
  }
  const GridPoseBuilder builder(spec, model);
  const int nu = static_cast<int>(map.du.size()), nv = static_cast<int>(map.dv.size());
  map.values.resize(static_cast<size_t>(nu) * nv);
  double best = -1.0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const Eigen::Isometry3d T = builder.pose(map.du[i], map.dv[j]);
      const FitnessValue f = fitness.evaluate(T.linear(), T.translation());
      map.values[static_cast<size_t>(j) * nu + i] = f;
      best = std::max(best, f.total);
    }
  // The plateau of the best value: its point nearest the plateau's mean (in grid steps).
  double mi = 0, mj = 0, n = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      if (map.at(i, j).total == best) mi += i, mj += j, ++n;
  mi /= n, mj /= n;
  double nearest = INFINITY;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      if (map.at(i, j).total == best) {
        const double d2 = (i - mi) * (i - mi) + (j - mj) * (j - mj);
        if (d2 < nearest) nearest = d2, map.peak_i = i, map.peak_j = j;
      }
  map.peak = map.at(map.peak_i, map.peak_j);
  map.T_peak = builder.pose(map.du[map.peak_i], map.dv[map.peak_j]);
  return map;
}

}  // namespace vdock
