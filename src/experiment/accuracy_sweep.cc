#include "experiment/accuracy_sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "estimate/apriltag_estimator.h"
#include "estimate/blob_estimator.h"
#include "estimate/rmga/rmga_estimator.h"
#include "experiment/shard.h"
#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace vdock::experiment {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

std::string lightingName(double lux) {
  if (lux >= 500) return "day";
  if (lux > 0) return "night";
  return "dark";
}

void scoreEstimate(const PoseEstimate& e, const Eigen::Isometry3d& T_truth,
                   double detection_limit_mm, AccuracyRow* r) {
  r->T_left_marker_truth = T_truth;
  r->T_left_marker_estimate = e.T_left_marker;
  r->reported = e.detected;
  r->position_error_mm = (e.T_left_marker.translation() - T_truth.translation()).norm();
  r->rotation_error_deg = rotationAngleBetween(e.T_left_marker, T_truth) / kDeg;
  r->detected = e.detected && r->position_error_mm < detection_limit_mm;
  r->fitness = e.fitness;
  r->time_ms = e.time_ms;
  r->reason = e.reason;
  r->position_sigma_mm = e.position_sigma_mm;
  r->rotation_sigma_deg = e.rotation_sigma_deg;
}

std::vector<Eigen::Isometry3d> sweepPoses(const AccuracySweepOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < o.poses; ++i) {
    const double d =
        o.distance_min_mm + 0.5 * (u(rng) + 1.0) * (o.distance_max_mm - o.distance_min_mm);
    // Centred between the two cameras of the built-in rig (baseline 120 mm along x).
    const Eigen::Vector3d t(60.0 + o.lateral_mm * u(rng), o.vertical_mm * u(rng), d);
    const double yaw = o.tilt_deg * u(rng) * kDeg, pitch = o.tilt_deg * u(rng) * kDeg,
                 roll = o.roll_deg * u(rng) * kDeg;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotationFromYawPitchRoll(yaw, pitch, roll);
    T.translation() = t;
    poses.push_back(T);
  }
  return poses;
}

int accuracyConditionCount(const AccuracySweepOptions& o) {
  return static_cast<int>(o.ftu.size() * o.lux.size() * o.leds.size());
}

std::vector<AccuracyRow> runAccuracySweep(
    const AccuracySweepOptions& o,
    const std::function<void(int, int, const std::string&)>& progress,
    const std::vector<int>* conditions,
    const std::function<void(int, const std::vector<AccuracyRow>&)>& condition) {
  std::ostringstream yaml;
  yaml << "marker: {apriltag: {id: " << o.tag_id << ", size_mm: " << o.tag_size_mm << "}}\n";
  sim::Scene scene = sim::parseScene(yaml.str(), "accuracy sweep", ".");
  const Eigen::Isometry3d T_world_left = scene.frames[0].T_world_left;
  sim::StereoRenderer renderer(scene);
  const std::vector<Eigen::Isometry3d> poses = sweepPoses(o);

  // The estimators see the calibration and the marker model (what vdock estimate reads).
  RmgaOptions ro;
  ro.search.generations = o.generations;
  ro.search.seed = o.seed;
  ro.verify = o.verify;
  RmgaOptions ro_plain = ro;
  ro_plain.refinement.enabled = false;
  RmgaEstimator rmga(scene.rig, scene.marker, ro), rmga_plain(scene.rig, scene.marker, ro_plain);
  BlobEstimator blobs(scene.rig, scene.marker);
  AprilTagOptions to;
  to.tag_id = o.tag_id;
  to.tag_size_mm = o.tag_size_mm;
  AprilTagEstimator tag(scene.rig, scene.marker, to);

  std::vector<AccuracyRow> rows;
  const int total = conditions ? static_cast<int>(conditions->size()) : accuracyConditionCount(o);
  int done = 0, c = -1;
  size_t next = 0;  // in `conditions`
  for (double ftu : o.ftu)
    for (double lux : o.lux)
      for (bool leds : o.leds) {
        ++c;
        if (conditions && (next >= conditions->size() || (*conditions)[next] != c)) continue;
        ++next;
        const size_t first_row = rows.size();
        // The frames before this condition's: every condition renders poses x (tracking+1).
        uint64_t frame_counter =
            static_cast<uint64_t>(c) * poses.size() * static_cast<uint64_t>(o.tracking_frames + 1);
        renderer.setWater(sim::Water{ftu});
        sim::Light light = scene.light;
        light.ambient_lux = lux;
        light.led_current_ma = lux >= 500 ? o.led_current_ma_day : o.led_current_ma_night;
        if (!leds) light.led_current_ma.clear();
        renderer.setLight(light);
        std::map<std::string, int> det;
        for (size_t i = 0; i < poses.size(); ++i) {
          const Eigen::Isometry3d& T_truth = poses[i];
          const auto score = [&](const std::string& method, const PoseEstimate& e) {
            AccuracyRow r;
            r.method = method;
            r.lighting = lightingName(lux);
            r.ftu = ftu;
            r.lux = lux;
            r.leds = leds;
            r.pose_index = static_cast<int>(i);
            scoreEstimate(e, T_truth, o.detection_limit_mm, &r);
            det[method] += r.detected;
            rows.push_back(r);
          };
          rmga.reset();
          rmga_plain.reset();
          PoseEstimate e_rmga, e_plain, e_blobs, e_tag;
          for (int f = 0; f <= o.tracking_frames; ++f) {
            const sim::RenderedPair pair = renderer.render(T_world_left, T_truth, frame_counter++);
            e_rmga = rmga.estimate(pair.left, pair.right);
            e_plain = rmga_plain.estimate(pair.left, pair.right);
            if (f == 0) {  // single-frame methods: the first render
              e_blobs = blobs.estimate(pair.left, pair.right);
              e_tag = tag.estimate(pair.left, pair.right);
            }
          }
          score("rmga", e_rmga);
          score("rmga_norefine", e_plain);
          score("blobs", e_blobs);
          score("apriltag", e_tag);
        }
        ++done;
        if (progress) {
          std::ostringstream line;
          line << "ftu " << ftu << " " << lightingName(lux) << " leds " << (leds ? "on" : "off")
               << ": detected/" << poses.size() << " rmga " << det["rmga"] << ", rmga_norefine "
               << det["rmga_norefine"] << ", blobs " << det["blobs"] << ", apriltag "
               << det["apriltag"];
          progress(done, total, line.str());
        }
        if (condition)
          condition(
              c, std::vector<AccuracyRow>(rows.begin() + static_cast<long>(first_row), rows.end()));
      }
  return rows;
}

namespace {
nlohmann::json isometryJson(const Eigen::Isometry3d& T) {
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) m.push_back(rowNumber(T.matrix()(r, k)));
  return m;
}
Eigen::Isometry3d isometryFromJson(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 16) throw InputError("accuracy row", "T", "16 numbers expected");
  Eigen::Isometry3d T;
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) T.matrix()(r, k) = rowDouble(j[static_cast<size_t>(4 * r + k)]);
  return T;
}
}  // namespace

nlohmann::json accuracyRowJson(const AccuracyRow& r) {
  return {{"method", r.method},
          {"lighting", r.lighting},
          {"set", r.set},
          {"frame_id", r.frame_id},
          {"ftu", rowNumber(r.ftu)},
          {"lux", rowNumber(r.lux)},
          {"leds", r.leds},
          {"pose_index", r.pose_index},
          {"T_left_marker_truth", isometryJson(r.T_left_marker_truth)},
          {"T_left_marker_estimate", isometryJson(r.T_left_marker_estimate)},
          {"reported", r.reported},
          {"position_error_mm", rowNumber(r.position_error_mm)},
          {"rotation_error_deg", rowNumber(r.rotation_error_deg)},
          {"detected", r.detected},
          {"fitness", rowNumber(r.fitness)},
          {"time_ms", rowNumber(r.time_ms)},
          {"reason", r.reason},
          {"position_sigma_mm", rowNumber(r.position_sigma_mm)},
          {"rotation_sigma_deg", rowNumber(r.rotation_sigma_deg)}};
}

AccuracyRow accuracyRowFromJson(const nlohmann::json& j) {
  AccuracyRow r;
  try {
    r.method = j.at("method").get<std::string>();
    r.lighting = j.at("lighting").get<std::string>();
    r.set = j.at("set").get<std::string>();
    r.frame_id = j.at("frame_id").get<std::string>();
    r.ftu = rowDouble(j.at("ftu"));
    r.lux = rowDouble(j.at("lux"));
    r.leds = j.at("leds").get<bool>();
    r.pose_index = j.at("pose_index").get<int>();
    r.T_left_marker_truth = isometryFromJson(j.at("T_left_marker_truth"));
    r.T_left_marker_estimate = isometryFromJson(j.at("T_left_marker_estimate"));
    r.reported = j.at("reported").get<bool>();
    r.position_error_mm = rowDouble(j.at("position_error_mm"));
    r.rotation_error_deg = rowDouble(j.at("rotation_error_deg"));
    r.detected = j.at("detected").get<bool>();
    r.fitness = rowDouble(j.at("fitness"));
    r.time_ms = rowDouble(j.at("time_ms"));
    r.reason = j.at("reason").get<std::string>();
    r.position_sigma_mm = rowDouble(j.at("position_sigma_mm"));
    r.rotation_sigma_deg = rowDouble(j.at("rotation_sigma_deg"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("accuracy row", "", e.what());
  }
  return r;
}

std::vector<AccuracySummaryRow> summarise(const std::vector<AccuracyRow>& rows,
                                          const std::function<bool(const AccuracyRow&)>& filter) {
  using Key = std::tuple<std::string, double, std::string, bool>;
  std::map<Key, std::vector<const AccuracyRow*>> groups;
  std::vector<Key> order;
  for (const auto& r : rows) {
    if (filter && !filter(r)) continue;
    const Key k{r.method, r.ftu, r.lighting, r.leds};
    if (!groups.count(k)) order.push_back(k);
    groups[k].push_back(&r);
  }
  std::vector<AccuracySummaryRow> out;
  for (const auto& k : order) {
    const auto& g = groups[k];
    AccuracySummaryRow s;
    std::tie(s.method, s.ftu, s.lighting, s.leds) = k;
    s.frames = static_cast<int>(g.size());
    std::vector<double> pe, re;
    int false_reports = 0, with_sigma = 0, within = 0;
    for (const AccuracyRow* r : g) {
      if (r->detected) pe.push_back(r->position_error_mm), re.push_back(r->rotation_error_deg);
      if (r->reported && !r->detected) ++false_reports;
      if (r->reported && std::isfinite(r->position_sigma_mm) &&
          std::isfinite(r->rotation_sigma_deg)) {
        ++with_sigma;
        within += r->position_error_mm <= 3.0 * r->position_sigma_mm &&
                  r->rotation_error_deg <= 3.0 * r->rotation_sigma_deg;
      }
    }
    const double n = static_cast<double>(std::max<size_t>(g.size(), 1));
    s.detection_rate = static_cast<double>(pe.size()) / n;
    s.false_detection_rate = false_reports / n;
    if (with_sigma > 0) s.within_3_sigma_rate = static_cast<double>(within) / with_sigma;
    s.position_error_mm_median = quantile(pe, 0.5);
    s.position_error_mm_p95 = quantile(pe, 0.95);
    s.rotation_error_deg_median = quantile(re, 0.5);
    s.rotation_error_deg_p95 = quantile(re, 0.95);
    out.push_back(s);
  }
  return out;
}

}  // namespace vdock::experiment
