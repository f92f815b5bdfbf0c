#include "estimate/rmga/sphere_axis_rotation.h"

#include <cmath>

namespace vdock {

Eigen::Isometry3d turnedAboutAxis(const Eigen::Isometry3d& T, const Eigen::Vector3d& pivot,
                                  const Eigen::Vector3d& axis, double angle_rad) {
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
  turn.translation() = pivot - turn.linear() * pivot;
  return turn * T;
}

Eigen::Isometry3d bestRotationAboutSphereAxis(const MarkerFitness& fitness, const StereoRig& rig,
                                              const MarkerModel& model,
                                              const Eigen::Isometry3d& T_left_marker, int a, int b,
                                              double min_gain) {
  const Eigen::Isometry3d& T = T_left_marker;
  const Eigen::Vector3d ca = T * model.spheres[a].center_mm;
  const Eigen::Vector3d cb = T * model.spheres[b].center_mm;
  if ((cb - ca).norm() < 1e-6) return T;
  const Eigen::Vector3d pivot = 0.5 * (ca + cb);
  const Eigen::Vector3d axis = (cb - ca).normalized();
  const auto turned = [&](double angle_deg) {
    return turnedAboutAxis(T, pivot, axis, angle_deg * M_PI / 180.0);
  };
  const auto other_in_view = [&](const Eigen::Isometry3d& P) {
    for (int s = 0; s < static_cast<int>(model.spheres.size()); ++s) {
      if (s == a || s == b) continue;
      for (bool right : {false, true}) {
        const PinholeCamera& cam = right ? rig.right : rig.left;
        const Eigen::Vector3d c = (right ? rig.T_right_left * P : P) * model.spheres[s].center_mm;
        if (c.z() > 0 && cam.inImage(cam.project(c))) return true;
      }
    }
    return false;
  };
  const double fitness_T = fitness.evaluate(T).total;
  double best_deg = 0.0, best_f = fitness_T;
  const auto consider = [&](double angle_deg) {
    const Eigen::Isometry3d P = turned(angle_deg);
    if (!other_in_view(P)) return;
    const double f = fitness.evaluate(P).total;
    if (f > best_f) best_f = f, best_deg = angle_deg;
  };
  for (int step = 1; step < 72; ++step) consider(5.0 * step);
  if (best_deg == 0.0) return T;
  const double coarse_deg = best_deg;
  for (int step = -4; step <= 4; ++step)
    if (step != 0) consider(coarse_deg + step);
  return best_f >= fitness_T + min_gain ? turned(best_deg) : T;
}

}  // namespace vdock
