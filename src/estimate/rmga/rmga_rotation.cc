#include "estimate/rmga/rmga_rotation.h"

#include <algorithm>
#include <cmath>

#include "estimate/rmga/pose_hypotheses.h"
#include "geometry/se3.h"

namespace vdock {

std::string RotationOptions::validate() const {
  if (!(seen_score >= 0 && seen_score <= 1)) return "seen_score must be in [0, 1]";
  if (!(search_min_gain >= 0)) return "search_min_gain must be >= 0";
  if (!(contrast.min_significance > 0)) return "contrast.min_significance must be > 0";
  if (!(contrast.min_colour >= 0 && contrast.min_colour <= 1))
    return "contrast.min_colour must be in [0, 1]";
  if (!(contrast_min_move_radii >= 0)) return "contrast_min_move_radii must be >= 0";
  return "";
}

std::vector<int> seenSpheres(const StereoRig& rig, const MarkerModel& model,
                             const MarkerFitness& fitness, const Eigen::Isometry3d& T,
                             double seen_score) {
  std::vector<double> hue, bright, visible;
  fitness.sphereScores(T, &hue, &bright, &visible);
  const size_t n = model.spheres.size();
  // Projected centres and radii per view (left 0..n-1, right n..2n-1).
  std::vector<Eigen::Vector2d> uv(2 * n);
  std::vector<double> radius_px(2 * n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const auto& s = model.spheres[i];
    const Eigen::Vector3d pl = T * s.center_mm, pr = rig.T_right_left * pl;
    const PinholeCamera* cams[2] = {&rig.left, &rig.right};
    const Eigen::Vector3d* ps[2] = {&pl, &pr};
    for (int v = 0; v < 2; ++v) {
      if (ps[v]->z() <= s.radius_mm) continue;
      uv[v * n + i] = cams[v]->project(*ps[v]);
      radius_px[v * n + i] = cams[v]->fx() * s.radius_mm / ps[v]->z();
    }
  }
  std::vector<int> seen;
  for (size_t i = 0; i < n; ++i) {
    bool ok = false;
    for (size_t v : {i, n + i}) {
      if (visible[v] < 1.0 || std::max(hue[v], bright[v]) < seen_score) continue;
      // A view over the disk of another sphere matching its own hue at least as well is
      // no evidence of its own (a bright LED's glow scores brightness for any sphere).
      bool apart = true;
      const size_t first = v < n ? 0 : n;
      for (size_t k = first; k < first + n; ++k)
        if (k != v && radius_px[k] > 0 && hue[k] >= hue[v] &&
            (uv[k] - uv[v]).norm() < radius_px[k] + radius_px[v])
          apart = false;
      ok |= apart;
    }
    if (ok) seen.push_back(static_cast<int>(i));
  }
  return seen;
}

Eigen::Isometry3d rotationByPrior(const MarkerModel& model, const Eigen::Isometry3d& T, int a,
                                  int b, const Eigen::Isometry3d* last_fully_seen) {
  const Eigen::Vector3d ca = T * model.spheres[a].center_mm;
  const Eigen::Vector3d cb = T * model.spheres[b].center_mm;
  const Eigen::Vector3d pivot = 0.5 * (ca + cb);
  if ((cb - ca).norm() < 1e-6) return T;
  const Eigen::Vector3d axis = (cb - ca).normalized();
  Eigen::Isometry3d best = T;
  double best_score = -1e9;
  for (int step = 0; step < 360; ++step) {
    const Eigen::Isometry3d candidate = turnedAboutAxis(T, pivot, axis, step * M_PI / 180.0);
    double score;
    if (last_fully_seen) {
      score = -rotationAngleBetween(candidate, *last_fully_seen);
    } else {
      // Cosine between the front face's normal and the direction to the camera.
      const Eigen::Vector3d normal = -candidate.linear().col(2);
      score = normal.dot(-candidate.translation().normalized());
    }
    if (score > best_score) {
      best_score = score;
      best = candidate;
    }
  }
  return best;
}

void resolveUnobservableRotation(const StageFrame& frame, const RotationOptions& o,
                                 const Eigen::Isometry3d* last_fully_seen, PoseState* pose) {
  if (!o.resolve) return;
  const std::vector<int> on_both_rims = spheresOnBothRims(pose->rim_views);
  // 1. Two spheres on their rims: search the rotation about their axis on the fitness.
  if (on_both_rims.size() == 2) {
    const Eigen::Isometry3d T_turned =
        bestRotationAboutSphereAxis(frame.fitness, frame.rig, frame.model, pose->T, on_both_rims[0],
                                    on_both_rims[1], o.search_min_gain);
    if (!T_turned.isApprox(pose->T)) pose->adopt(T_turned, frame.fitness);
  }
  // 2. The spheres seen; a sphere whose rim was measured is seen however dim its labels.
  std::vector<int> seen = seenSpheres(frame.rig, frame.model, frame.fitness, pose->T, o.seen_score);
  for (size_t s = 0; s < pose->rim_views.size(); ++s)
    if (pose->rim_views[s] > 0 &&
        std::find(seen.begin(), seen.end(), static_cast<int>(s)) == seen.end())
      seen.push_back(static_cast<int>(s));
  std::sort(seen.begin(), seen.end());
  pose->fully_seen = seen.size() == frame.model.spheres.size();
  pose->observable = seen.size() >= 2;
  // 3. The open axis (the two on their rims, else the two seen): the other spheres looked
  // for by their contrast on the frames.
  std::vector<int> pair = on_both_rims;
  if (pair.size() != 2 && seen.size() == 2 && !pose->fully_seen) pair = seen;
  bool third_found = false;
  if (o.contrast_search && pair.size() == 2 && frame.hasFrames()) {
    const AxisContrastResult c =
        rotationAboutSphereAxisByContrast(frame.rig, frame.model, pose->T, pair[0], pair[1],
                                          *frame.frame_left, *frame.frame_right, o.contrast);
    if (c.found) {
      third_found = true;
      pose->located = true;
      pose->located_rms_px = c.fit_rms_px;
      // Where the fitness saw every sphere already, taken only when it moves one off the
      // place the fitness saw it at.
      if (!pose->fully_seen || largestSphereShiftRadii(frame.model, c.T_left_marker, pose->T) >
                                   o.contrast_min_move_radii) {
        pose->on_located_centres = true;
        pose->adopt(c.T_left_marker, frame.fitness);
      }
      pose->fully_seen = true;
      pose->observable = true;
    }
  }
  // 4. Still open with two seen: the prior.
  if (!third_found && seen.size() == 2 && !pose->fully_seen)
    pose->adopt(rotationByPrior(frame.model, pose->T, seen[0], seen[1], last_fully_seen),
                frame.fitness);
}

}  // namespace vdock
