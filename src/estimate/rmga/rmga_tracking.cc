#include "estimate/rmga/rmga_tracking.h"

#include <algorithm>
#include <cmath>

namespace vdock {

std::string TrackingOptions::validate() const {
  if (!(roi_margin_px >= 0 && std::isfinite(roi_margin_px))) return "roi_margin_px must be >= 0";
  if (!(roi_radius_scale >= 1 && std::isfinite(roi_radius_scale)))
    return "roi_radius_scale must be >= 1";
  if (!(reacquire_below_fraction >= 0 && reacquire_below_fraction <= 1))
    return "reacquire_below_fraction must be in [0, 1]";
  return "";
}

cv::Rect trackingRegion(const PinholeCamera& cam, const MarkerModel& model,
                        const Eigen::Isometry3d& T, const TrackingOptions& o) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& s : model.spheres) {
    const Eigen::Vector3d c = T * s.center_mm;
    if (c.z() <= 2.0 * s.radius_mm) return {0, 0, cam.width(), cam.height()};
    const Eigen::Vector2d uv = cam.project(c);
    const double r = o.roi_radius_scale * cam.fx() * s.radius_mm / c.z() + o.roi_margin_px;
    x0 = std::min(x0, uv.x() - r);
    y0 = std::min(y0, uv.y() - r);
    x1 = std::max(x1, uv.x() + r);
    y1 = std::max(y1, uv.y() + r);
  }
  const cv::Rect box(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)),
                     static_cast<int>(std::ceil(x1 - x0)) + 1,
                     static_cast<int>(std::ceil(y1 - y0)) + 1);
  return box & cv::Rect(0, 0, cam.width(), cam.height());
}

bool predictTrack(const TrackingOptions& o, TrackState* s) {
  if (!(o.predict_motion && s->have_last && s->have_velocity)) return false;
  s->last_T = s->velocity * s->last_T;
  return true;
}

bool shouldReacquire(const TrackingOptions& o, bool tracked, double fitness,
                     double fitness_before) {
  return tracked && fitness < o.reacquire_below_fraction * fitness_before;
}

void markReacquiring(TrackState* s) {
  s->have_last = false;
  s->have_velocity = false;
  s->frames_lost = std::max(s->frames_lost, 1);
}

void recordFrame(const TrackingOptions& o, bool detected, const Eigen::Isometry3d& T,
                 double fitness, bool fully_seen, TrackState* s) {
  s->frames_lost = detected ? 0 : s->frames_lost + 1;
  // The motion since the last detection, kept only across consecutive detections (last_T
  // holds the prediction when one was applied: the previous estimate is velocity^-1 last_T).
  if (detected && s->have_last) {
    const Eigen::Isometry3d previous =
        (o.predict_motion && s->have_velocity) ? s->velocity.inverse() * s->last_T : s->last_T;
    s->velocity = T * previous.inverse();
    s->have_velocity = true;
  } else {
    s->have_velocity = false;
  }
  s->have_last = detected;
  s->last_fully_seen = detected && fully_seen;
  s->last_T = T;
  s->last_fitness = detected ? fitness : 0.0;
}

void recordMissingFrame(TrackState* s) {
  ++s->frames_lost;
  s->have_last = false;
  s->have_velocity = false;
  s->last_fitness = 0.0;
  s->last_fully_seen = false;
}

}  // namespace vdock
