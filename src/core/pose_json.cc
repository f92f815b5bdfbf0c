#include "core/pose_json.h"

#include <cmath>

#include "core/error.h"

namespace vdock {

Eigen::Isometry3d requirePose(const nlohmann::json& object, const std::string& field,
                              const std::string& source, const std::string& path) {
  if (!object.contains(field) || !object[field].is_object())
    throw InputError(source, path + field,
                     "expected an object with position_mm and quaternion_wxyz");
  const auto& p = object[field];
  double t[3], q[4];
  const auto readArray = [&](const char* name, double* out, size_t n) {
    const std::string full = path + field + "." + name;
    if (!p.contains(name) || !p[name].is_array() || p[name].size() != n)
      throw InputError(source, full, "expected an array of " + std::to_string(n) + " numbers");
    for (size_t i = 0; i < n; ++i) {
      if (!p[name][i].is_number() || !std::isfinite(p[name][i].get<double>()))
        throw InputError(source, full, "expected an array of " + std::to_string(n) + " numbers");
      out[i] = p[name][i].get<double>();
    }
  };
  readArray("position_mm", t, 3);
  readArray("quaternion_wxyz", q, 4);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n < 1e-9)
    throw InputError(source, path + field + ".quaternion_wxyz", "expected a non-zero quaternion");
  // As geometry's makePose (core comes before geometry in the layer order).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return T;
}

nlohmann::json poseToJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d t = T.translation();
  return {{"position_mm", {t.x(), t.y(), t.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

}  // namespace vdock
