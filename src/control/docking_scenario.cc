#include "control/docking_scenario.h"

#include <cmath>
#include <set>

#include "core/error.h"
#include "core/json_file.h"

namespace vdock {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Reads the fields of one JSON object, remembers which it read, and rejects the rest.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& object, std::string source, std::string prefix)
      : object_(object), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!object_.is_object()) throw InputError(source_, prefixName(), "expected an object");
  }

  bool has(const std::string& key) {
    known_.insert(key);
    return object_.contains(key);
  }

  std::string field(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }

  double number(const std::string& key, double fallback) {
    if (!has(key)) return fallback;
    const auto& v = object_.at(key);
    if (!v.is_number()) throw InputError(source_, field(key), "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw InputError(source_, field(key), "expected a finite number");
    return d;
  }

  double positive(const std::string& key, double fallback) {
    const double d = number(key, fallback);
    if (!(d > 0)) throw InputError(source_, field(key), "expected a positive number");
    return d;
  }

  double nonNegative(const std::string& key, double fallback) {
    const double d = number(key, fallback);
    if (!(d >= 0)) throw InputError(source_, field(key), "expected a number >= 0");
    return d;
  }

  int64_t integer(const std::string& key, int64_t fallback, int64_t min_value) {
    if (!has(key)) return fallback;
    const auto& v = object_.at(key);
    if (!v.is_number_integer()) throw InputError(source_, field(key), "expected an integer");
    const int64_t i = v.get<int64_t>();
    if (i < min_value)
      throw InputError(source_, field(key), "expected an integer >= " + std::to_string(min_value));
    return i;
  }

  std::string string(const std::string& key, const std::string& fallback) {
    if (!has(key)) return fallback;
    const auto& v = object_.at(key);
    if (!v.is_string()) throw InputError(source_, field(key), "expected a string");
    return v.get<std::string>();
  }

  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback) {
    if (!has(key)) return fallback;
    const auto& v = object_.at(key);
    if (!v.is_array() || v.size() != 3) throw InputError(source_, field(key), "expected [x, y, z]");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        throw InputError(source_, field(key), "expected three finite numbers");
      out[i] = v[i].get<double>();
    }
    return out;
  }

  Eigen::Vector2d vector2(const std::string& key, const Eigen::Vector2d& fallback) {
    if (!has(key)) return fallback;
    const auto& v = object_.at(key);
    if (!v.is_array() || v.size() != 2) throw InputError(source_, field(key), "expected [x, y]");
    Eigen::Vector2d out;
    for (int i = 0; i < 2; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        throw InputError(source_, field(key), "expected two finite numbers");
      out[i] = v[i].get<double>();
    }
    return out;
  }

  // Exactly n finite numbers.
  std::vector<double> numbers(const std::string& key, size_t n) {
    const auto& v = object_.at(key);
    if (!v.is_array() || v.size() != n)
      throw InputError(source_, field(key), "expected " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& e : v) {
      if (!e.is_number() || !std::isfinite(e.get<double>()))
        throw InputError(source_, field(key), "expected finite numbers");
      out.push_back(e.get<double>());
    }
    return out;
  }

  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const auto& v = object_.at(key);
    if (!v.is_boolean()) throw InputError(source_, field(key), "expected true or false");
    return v.get<bool>();
  }

  // The raw value of an optional key (nullptr when absent).
  const nlohmann::json* raw(const std::string& key) {
    if (!has(key)) return nullptr;
    return &object_.at(key);
  }

  Eigen::Vector3d requiredVector3(const std::string& key) {
    if (!has(key)) throw InputError(source_, field(key), "missing (expected [x, y, z])");
    return vector3(key, Eigen::Vector3d::Zero());
  }

  // A rotation matrix as nine numbers, row-major; must be orthonormal with det +1.
  Eigen::Matrix3d rotation(const std::string& key, const Eigen::Matrix3d& fallback) {
    if (!has(key)) return fallback;
    const auto& v = object_.at(key);
    if (!v.is_array() || v.size() != 9)
      throw InputError(source_, field(key), "expected a rotation as 9 numbers, row-major");
    Eigen::Matrix3d R;
    for (int i = 0; i < 9; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        throw InputError(source_, field(key), "expected 9 finite numbers");
      R(i / 3, i % 3) = v[i].get<double>();
    }
    if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        std::abs(R.determinant() - 1) > 1e-6)
      throw InputError(source_, field(key), "expected a rotation (orthonormal, determinant +1)");
    return R;
  }

  ObjectReader child(const std::string& key) {
    known_.insert(key);
    static const nlohmann::json empty = nlohmann::json::object();
    return ObjectReader(object_.contains(key) ? object_.at(key) : empty, source_, field(key));
  }

  ObjectReader requiredChild(const std::string& key) {
    if (!has(key)) throw InputError(source_, field(key), "missing (expected an object)");
    return child(key);
  }

  // Throws on the first key that no accessor asked for.
  void rejectUnknown() const {
    for (const auto& item : object_.items())
      if (!known_.count(item.key())) throw InputError(source_, field(item.key()), "unknown key");
  }

 private:
  std::string prefixName() const { return prefix_; }

  const nlohmann::json& object_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> known_;
};

nlohmann::json rowMajor(const Eigen::Matrix3d& R) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 9; ++i) a.push_back(R(i / 3, i % 3));
  return a;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// A file path field: "builtin"-style keywords stay, relative paths join base_dir.
std::string resolvePath(const std::string& value, const std::string& keyword,
                        const std::filesystem::path& base_dir) {
  if (value == keyword || base_dir.empty()) return value;
  const std::filesystem::path p(value);
  return p.is_absolute() ? value : (base_dir / p).lexically_normal().string();
}

}  // namespace

RovConfig DockingScenario::rovConfig() const {
  RovConfig config;
  config.body.water_density_kg_m3 = water_density_kg_m3;
  config.thruster = t200Curve(thruster_supply_v);
  config.thruster.deadband_v = thruster_deadband_v;
  config.allocation(3, kYawChannel) = yaw_moment_arm_m;
  config.current_world_mps = current_world_mps;
  config.thrust_noise_fraction = thrust_noise_fraction;
  config.seed = seed;
  if (pool_limits) {
    // The pool in ROV world coordinates (see rovWorldInPool): x = x_pool - ox,
    // y = oy - y_pool, z = depth - z_pool; shrunk by the vehicle's half extent.
    const Eigen::Vector3d& size = render.pool_size_mm;
    const Eigen::Vector2d& o = render.surface_origin_mm;
    const Eigen::Vector3d half = vehicle_half_extent_mm;
    config.limits.enabled = true;
    config.limits.min_m = Eigen::Vector3d(-0.5 * size.x() - o.x() + half.x(),
                                          o.y() - 0.5 * size.y() + half.y(), half.z()) /
                          1000.0;
    config.limits.max_m = Eigen::Vector3d(0.5 * size.x() - o.x() - half.x(),
                                          o.y() + 0.5 * size.y() - half.y(), size.z() - half.z()) /
                          1000.0;
  }
  return config;
}

RelativePoseAxes DockingScenario::axes() const {
  RelativePoseAxes a;
  a.R_vehicle_left = T_vehicle_left.linear();
  a.R_marker_dock = R_marker_dock;
  return a;
}

const std::vector<std::pair<std::string, double>>& DockingRenderSettings::ledCurrentsAt(
    double lux) const {
  for (const LedCurrentStep& step : led_schedule)
    if (lux < step.below_lux) return step.led_current_ma;
  return led_current_ma;
}

double DockingScenario::illuminanceAt(double time_s) const {
  double lux = illuminance_lux;
  for (const IlluminanceStep& step : illuminance_schedule)
    if (time_s >= step.from_s - 1e-9) lux = step.lux;
  return lux;
}

Eigen::Isometry3d DockingScenario::rovWorldInPool() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  T.translation() = Eigen::Vector3d(render.surface_origin_mm.x(), render.surface_origin_mm.y(),
                                    render.pool_size_mm.z());
  return T;
}

Eigen::Isometry3d DockingScenario::T_world_marker() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(marker_facing_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               R_marker_dock.transpose();
  T.translation() = p_world_marker;
  return T;
}

DockingScenario parseDockingScenario(const nlohmann::json& root, const std::string& source,
                                     const std::filesystem::path& base_dir) {
  DockingScenario s;
  s.source = source;
  ObjectReader top(root, source, "");
  s.seed = static_cast<uint64_t>(top.integer("seed", 1, 0));

  {
    ObjectReader r = top.child("timing");
    s.physics_rate_hz = r.positive("physics_rate_hz", s.physics_rate_hz);
    if (s.physics_rate_hz < 200)
      throw InputError(source, r.field("physics_rate_hz"), "expected at least 200 Hz");
    s.frame_rate_hz = r.positive("frame_rate_hz", s.frame_rate_hz);
    if (s.frame_rate_hz > s.physics_rate_hz)
      throw InputError(source, r.field("frame_rate_hz"), "expected at most physics_rate_hz");
    s.timeout_s = r.positive("timeout_s", s.timeout_s);
    s.control_latency_s = r.nonNegative("control_latency_s", s.control_latency_s);
    if (s.control_latency_s > 1.0)
      throw InputError(source, r.field("control_latency_s"), "expected at most 1 s");
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.requiredChild("vehicle");
    {
      ObjectReader start = r.requiredChild("start");
      const Eigen::Vector3d p = start.requiredVector3("position_mm");
      s.start = vehicleStateAt(p, start.number("yaw_deg", 0) * kDegToRad);
      start.rejectUnknown();
    }
    s.water_density_kg_m3 = r.positive("water_density_kg_m3", s.water_density_kg_m3);
    s.thruster_supply_v = r.positive("thruster_supply_v", s.thruster_supply_v);
    s.thruster_deadband_v = r.nonNegative("thruster_deadband_v", s.thruster_deadband_v);
    if (!s.rovConfig().thruster.isValid())
      throw InputError(source, r.field("thruster_deadband_v"), "expected less than 2.5 V");
    s.thrust_noise_fraction = r.nonNegative("thrust_noise_fraction", s.thrust_noise_fraction);
    s.yaw_moment_arm_m = r.positive("yaw_moment_arm_m", s.yaw_moment_arm_m);
    s.pool_limits = r.boolean("pool_limits", s.pool_limits);
    s.vehicle_half_extent_mm = r.vector3("half_extent_mm", s.vehicle_half_extent_mm);
    if ((s.vehicle_half_extent_mm.array() < 0).any())
      throw InputError(source, r.field("half_extent_mm"), "expected non-negative half extents");
    if (r.has("depth_sensor")) {
      ObjectReader ds = r.child("depth_sensor");
      s.navigation.depth.enabled = ds.boolean("enabled", true);
      s.navigation.depth.noise_mm = ds.nonNegative("noise_mm", s.navigation.depth.noise_mm);
      s.navigation.depth.bias_mm = ds.number("bias_mm", s.navigation.depth.bias_mm);
      s.navigation.depth.resolution_mm =
          ds.nonNegative("resolution_mm", s.navigation.depth.resolution_mm);
      ds.rejectUnknown();
    }
    if (r.has("heading_sensor")) {
      ObjectReader hs = r.child("heading_sensor");
      HeadingSensorConfig& h = s.navigation.heading;
      h.enabled = hs.boolean("enabled", true);
      h.noise_rad = hs.nonNegative("noise_deg", h.noise_rad / kDegToRad) * kDegToRad;
      h.drift_rad_per_sqrt_s =
          hs.nonNegative("drift_deg_per_sqrt_s", h.drift_rad_per_sqrt_s / kDegToRad) * kDegToRad;
      h.rate_noise_radps =
          hs.nonNegative("rate_noise_deg_s", h.rate_noise_radps / kDegToRad) * kDegToRad;
      hs.rejectUnknown();
    }
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.child("camera");
    s.T_vehicle_left.linear() =
        r.rotation("R_vehicle_left", RelativePoseAxes::forwardCameraRotation());
    s.T_vehicle_left.translation() = r.vector3("t_vehicle_left_mm", Eigen::Vector3d(250, 0, 0));
    s.render.calibration =
        resolvePath(r.string("calibration", s.render.calibration), "builtin", base_dir);
    if (s.render.calibration.empty())
      throw InputError(source, r.field("calibration"), "expected a file path or \"builtin\"");
    s.render.camera_noise = r.boolean("noise", s.render.camera_noise);
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.requiredChild("marker");
    s.p_world_marker = r.requiredVector3("position_mm");
    s.marker_facing_yaw = r.number("facing_yaw_deg", 0) * kDegToRad;
    s.render.marker_model = resolvePath(r.string("model", s.render.marker_model), "seed", base_dir);
    if (s.render.marker_model.empty())
      throw InputError(source, r.field("model"), "expected a file path or \"seed\"");
    const auto currents = [&source](const nlohmann::json& leds, const std::string& f) {
      if (!leds.is_object())
        throw InputError(source, f, "expected an object of colour: mA, e.g. {\"red\": 7}");
      std::vector<std::pair<std::string, double>> out;
      for (const auto& [color, value] : leds.items()) {
        if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0 ||
            value.get<double>() > 16)
          throw InputError(source, f + "." + color, "expected a current in 0..16 mA");
        out.emplace_back(color, value.get<double>());
      }
      return out;
    };
    if (const nlohmann::json* leds = r.raw("led_current_ma"))
      s.render.led_current_ma = currents(*leds, r.field("led_current_ma"));
    if (const nlohmann::json* schedule = r.raw("led_schedule")) {
      const std::string f = r.field("led_schedule");
      if (!schedule->is_array())
        throw InputError(source, f,
                         "expected a list of {\"below_lux\": E, \"led_current_ma\": {...}}");
      for (size_t i = 0; i < schedule->size(); ++i) {
        ObjectReader e((*schedule)[i], source, f + "[" + std::to_string(i) + "]");
        if (!e.has("below_lux") || !e.has("led_current_ma"))
          throw InputError(source, e.field(e.has("below_lux") ? "led_current_ma" : "below_lux"),
                           "missing");
        LedCurrentStep step;
        step.below_lux = e.positive("below_lux", 0);
        step.led_current_ma = currents(*e.raw("led_current_ma"), e.field("led_current_ma"));
        if (!s.render.led_schedule.empty() &&
            step.below_lux <= s.render.led_schedule.back().below_lux)
          throw InputError(source, e.field("below_lux"), "expected strictly increasing lux");
        e.rejectUnknown();
        s.render.led_schedule.push_back(step);
      }
    }
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.child("water");
    s.current_world_mps = r.vector3("current_mps", s.current_world_mps);
    if (s.current_world_mps.norm() > 5)
      throw InputError(source, r.field("current_mps"), "expected a current below 5 m/s");
    s.turbidity_ftu = r.nonNegative("turbidity_ftu", s.turbidity_ftu);
    s.illuminance_lux = r.nonNegative("illuminance_lux", s.illuminance_lux);
    if (const nlohmann::json* schedule = r.raw("illuminance_schedule")) {
      const std::string f = r.field("illuminance_schedule");
      if (!schedule->is_array())
        throw InputError(source, f, "expected a list of {\"from_s\": t, \"lux\": E}");
      for (size_t i = 0; i < schedule->size(); ++i) {
        ObjectReader e((*schedule)[i], source, f + "[" + std::to_string(i) + "]");
        if (!e.has("from_s") || !e.has("lux"))
          throw InputError(source, e.field(e.has("from_s") ? "lux" : "from_s"), "missing");
        IlluminanceStep step{e.nonNegative("from_s", 0), e.nonNegative("lux", 0)};
        if (!s.illuminance_schedule.empty() && step.from_s <= s.illuminance_schedule.back().from_s)
          throw InputError(source, e.field("from_s"), "expected strictly increasing times");
        e.rejectUnknown();
        s.illuminance_schedule.push_back(step);
      }
    }
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.child("estimator");
    s.generations_per_frame =
        static_cast<int>(r.integer("generations_per_frame", s.generations_per_frame, 1));
    s.render.population = static_cast<int>(r.integer("population", s.render.population, 4));
    s.render.predict_motion = r.boolean("predict_motion", s.render.predict_motion);
    s.render.blob_consistency = r.boolean("blob_consistency", s.render.blob_consistency);
    s.render.axis_contrast_search =
        r.boolean("axis_contrast_search", s.render.axis_contrast_search);
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.child("pool");
    s.render.pool_size_mm = r.vector3("size_mm", s.render.pool_size_mm);
    if (!(s.render.pool_size_mm.minCoeff() > 0))
      throw InputError(source, r.field("size_mm"), "expected positive length, width and depth");
    s.render.surface_origin_mm = r.vector2("surface_origin_mm", s.render.surface_origin_mm);
    if (std::abs(s.render.surface_origin_mm.x()) >= 0.5 * s.render.pool_size_mm.x() ||
        std::abs(s.render.surface_origin_mm.y()) >= 0.5 * s.render.pool_size_mm.y())
      throw InputError(source, r.field("surface_origin_mm"), "expected a point inside the pool");
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.child("controller");
    const std::string yaw = r.string("yaw_measure", "eps3");
    if (yaw == "eps3")
      s.controller.yaw_measure = YawMeasure::kEps3;
    else if (yaw == "yaw")
      s.controller.yaw_measure = YawMeasure::kYawAngle;
    else
      throw InputError(source, r.field("yaw_measure"), "expected \"eps3\" or \"yaw\"");
    {
      ObjectReader g = r.child("gains");
      SeedPGains& k = s.controller.gains;
      k.x_v_per_mm = g.number("x_v_per_mm", k.x_v_per_mm);
      k.yaw_v = g.number("yaw_v", k.yaw_v);
      k.z_v_per_mm = g.number("z_v_per_mm", k.z_v_per_mm);
      k.y_v_per_mm = g.number("y_v_per_mm", k.y_v_per_mm);
      g.rejectUnknown();
    }
    {
      ObjectReader g = r.child("derivative_gains");
      DerivativeGains& k = s.controller.derivative_gains;
      k.x_v_s_per_mm = g.number("x_v_s_per_mm", k.x_v_s_per_mm);
      k.yaw_v_s = g.number("yaw_v_s", k.yaw_v_s);
      k.z_v_s_per_mm = g.number("z_v_s_per_mm", k.z_v_s_per_mm);
      k.y_v_s_per_mm = g.number("y_v_s_per_mm", k.y_v_s_per_mm);
      g.rejectUnknown();
    }
    {
      ObjectReader g = r.child("integral_gains");
      IntegralGains& k = s.controller.integral_gains;
      k.x_v_per_mm_s = g.number("x_v_per_mm_s", k.x_v_per_mm_s);
      k.z_v_per_mm_s = g.number("z_v_per_mm_s", k.z_v_per_mm_s);
      k.y_v_per_mm_s = g.number("y_v_per_mm_s", k.y_v_per_mm_s);
      g.rejectUnknown();
    }
    s.controller.integral_limit_v = r.positive("integral_limit_v", s.controller.integral_limit_v);
    if (s.controller.integral_limit_v > 2.5)
      throw InputError(source, r.field("integral_limit_v"), "expected at most 2.5 V");
    s.controller.integral_band_mm = r.positive("integral_band_mm", s.controller.integral_band_mm);
    s.controller.rate_filter_time_s =
        r.nonNegative("rate_filter_time_s", s.controller.rate_filter_time_s);
    if (r.has("command_limit_v")) {
      const std::vector<double> l = r.numbers("command_limit_v", 4);
      for (int i = 0; i < 4; ++i) {
        if (!(l[i] > 0 && l[i] <= 2.5))
          throw InputError(source, r.field("command_limit_v"),
                           "expected four offsets from neutral in (0, 2.5] V (surge, yaw, heave, "
                           "sway)");
        s.controller.command_limit_v[i] = l[i];
      }
    }
    s.R_marker_dock = r.rotation("R_marker_dock", s.R_marker_dock);
    r.rejectUnknown();
  }
  {
    ObjectReader r = top.child("docking");
    DockingThresholds& d = s.thresholds;
    d.detect_fitness = r.nonNegative("detect_fitness", d.detect_fitness);
    d.servo_setpoint.x = r.positive("servo_x_mm", d.servo_setpoint.x);
    d.servo_setpoint.y = r.number("servo_y_mm", d.servo_setpoint.y);
    d.servo_setpoint.z = r.number("servo_z_mm", d.servo_setpoint.z);
    d.servo_setpoint.yaw = r.number("servo_yaw_deg", d.servo_setpoint.yaw / kDegToRad) * kDegToRad;
    if (std::abs(d.servo_setpoint.yaw) >= M_PI)
      throw InputError(source, r.field("servo_yaw_deg"), "expected within (-180, 180)");
    d.align_tolerance_x_mm = r.positive("align_tolerance_x_mm", d.align_tolerance_x_mm);
    d.align_tolerance_y_mm = r.positive("align_tolerance_y_mm", d.align_tolerance_y_mm);
    d.align_tolerance_z_mm = r.positive("align_tolerance_z_mm", d.align_tolerance_z_mm);
    d.align_tolerance_yaw =
        r.positive("align_tolerance_yaw_deg", d.align_tolerance_yaw / kDegToRad) * kDegToRad;
    if (d.align_tolerance_yaw >= M_PI)
      throw InputError(source, r.field("align_tolerance_yaw_deg"), "expected below 180");
    d.align_periods = static_cast<int>(r.integer("align_periods", d.align_periods, 1));
    d.approach_start_x_mm = r.positive("approach_start_x_mm", d.approach_start_x_mm);
    d.approach_end_x_mm = r.positive("approach_end_x_mm", d.approach_end_x_mm);
    if (!(d.approach_start_x_mm > d.approach_end_x_mm))
      throw InputError(source, r.field("approach_end_x_mm"),
                       "expected less than approach_start_x_mm (the approach closes in)");
    d.approach_speed_mm_s = r.positive("approach_speed_mm_s", d.approach_speed_mm_s);
    d.servo_ramp_mm_s = r.nonNegative("servo_ramp_mm_s", d.servo_ramp_mm_s);
    d.docked_tolerance_x_mm = r.nonNegative("docked_tolerance_x_mm", d.docked_tolerance_x_mm);
    d.docked_periods = static_cast<int>(r.integer("docked_periods", d.docked_periods, 1));
    d.missed_periods_to_lose =
        static_cast<int>(r.integer("missed_periods_to_lose", d.missed_periods_to_lose, 1));
    d.lost_hold_s = r.nonNegative("lost_hold_s", d.lost_hold_s);
    d.search_yaw_offset_v = r.number("search_yaw_offset_v", d.search_yaw_offset_v);
    if (std::abs(d.search_yaw_offset_v) > 2.5)
      throw InputError(source, r.field("search_yaw_offset_v"), "expected within +-2.5 V");
    d.search_surge_offset_v = r.number("search_surge_offset_v", d.search_surge_offset_v);
    if (std::abs(d.search_surge_offset_v) > 2.5)
      throw InputError(source, r.field("search_surge_offset_v"), "expected within +-2.5 V");
    d.search_creep_s = r.nonNegative("search_creep_s", d.search_creep_s);
    d.search_creep_ramp_after_s =
        r.nonNegative("search_creep_ramp_after_s", d.search_creep_ramp_after_s);
    d.search_creep_ramp_v_per_s =
        r.nonNegative("search_creep_ramp_v_per_s", d.search_creep_ramp_v_per_s);
    d.search_creep_max_v = r.nonNegative("search_creep_max_v", d.search_creep_max_v);
    if (d.search_creep_max_v > 2.5)
      throw InputError(source, r.field("search_creep_max_v"), "expected at most 2.5 V");
    if (d.search_creep_ramp_v_per_s > 0 && !(d.search_creep_max_v > d.search_surge_offset_v))
      throw InputError(source, r.field("search_creep_max_v"),
                       "expected above search_surge_offset_v when search_creep_ramp_v_per_s > 0");
    d.search_brake_fitness = r.nonNegative("search_brake_fitness", d.search_brake_fitness);
    if (d.search_brake_fitness > 2)
      throw InputError(source, r.field("search_brake_fitness"), "expected at most 2");
    d.search_brake_hold_s = r.nonNegative("search_brake_hold_s", d.search_brake_hold_s);
    d.search_candidate_fitness =
        r.nonNegative("search_candidate_fitness", d.search_candidate_fitness);
    if (d.search_candidate_fitness > 2)
      throw InputError(source, r.field("search_candidate_fitness"), "expected at most 2 (0 = off)");
    d.search_candidate_hold_s = r.positive("search_candidate_hold_s", d.search_candidate_hold_s);
    d.search_candidate_surge_v = r.number("search_candidate_surge_v", d.search_candidate_surge_v);
    if (std::abs(d.search_candidate_surge_v) > 2.5)
      throw InputError(source, r.field("search_candidate_surge_v"), "expected within +-2.5 V");
    d.search_candidate_close_mm =
        r.nonNegative("search_candidate_close_mm", d.search_candidate_close_mm);
    d.search_creep_facing =
        r.nonNegative("search_creep_facing_deg", d.search_creep_facing / kDegToRad) * kDegToRad;
    if (d.search_creep_facing > M_PI)
      throw InputError(source, r.field("search_creep_facing_deg"),
                       "expected at most 180 (0 = off)");
    d.search_heading_hold_v_per_rad =
        r.nonNegative("search_heading_hold_v_per_rad", d.search_heading_hold_v_per_rad);
    d.search_sweep = r.nonNegative("search_sweep_deg", d.search_sweep / kDegToRad) * kDegToRad;
    if (d.search_sweep > M_PI)
      throw InputError(source, r.field("search_sweep_deg"), "expected at most 180");
    d.search_sweep_period_s = r.positive("search_sweep_period_s", d.search_sweep_period_s);
    d.search_sweep_after_creep = r.boolean("search_sweep_after_creep", d.search_sweep_after_creep);
    if (r.has("search_heading_deg")) {
      d.search_heading = r.number("search_heading_deg", 0.0) * kDegToRad;
      if (!(std::abs(d.search_heading) <= M_PI))
        throw InputError(source, r.field("search_heading_deg"), "expected within +-180");
      d.has_search_heading = true;
    }
    d.gate_position_mm = r.nonNegative("gate_position_mm", d.gate_position_mm);
    d.gate_speed_mm_s = r.nonNegative("gate_speed_mm_s", d.gate_speed_mm_s);
    d.gate_yaw = r.nonNegative("gate_yaw_deg", d.gate_yaw / kDegToRad) * kDegToRad;
    d.gate_yaw_rate = r.nonNegative("gate_yaw_rate_deg_s", d.gate_yaw_rate / kDegToRad) * kDegToRad;
    d.estimate_filter_time_s = r.nonNegative("estimate_filter_time_s", d.estimate_filter_time_s);
    d.yaw_filter_time_s = r.nonNegative("yaw_filter_time_s", d.yaw_filter_time_s);
    d.coast_on_prediction = r.boolean("coast_on_prediction", d.coast_on_prediction);
    d.depth_hold_v_per_mm = r.nonNegative("depth_hold_v_per_mm", d.depth_hold_v_per_mm);
    if (d.depth_hold_v_per_mm > 1)
      throw InputError(source, r.field("depth_hold_v_per_mm"), "expected at most 1 V/mm");
    d.approach_hold_periods =
        static_cast<int>(r.integer("approach_hold_periods", d.approach_hold_periods, 0));
    d.approach_resume_s = r.nonNegative("approach_resume_s", d.approach_resume_s);
    if (r.has("tolerance")) {
      ObjectReader t = r.child("tolerance");
      DockTolerance& tol = s.dock_tolerance;
      tol.x_mm = t.positive("x_mm", tol.x_mm);
      tol.y_mm = t.positive("y_mm", tol.y_mm);
      tol.z_mm = t.positive("z_mm", tol.z_mm);
      tol.yaw = t.positive("yaw_deg", tol.yaw / kDegToRad) * kDegToRad;
      if (tol.yaw >= M_PI) throw InputError(source, t.field("yaw_deg"), "expected below 180");
      t.rejectUnknown();
    }
    r.rejectUnknown();
  }
  if (top.has("tracker")) {
    ObjectReader r = top.child("tracker");
    RelativePoseTrackerConfig& c = s.thresholds.tracker;
    c.enabled = r.boolean("enabled", true);
    c.reference_range_mm = r.positive("reference_range_mm", c.reference_range_mm);
    c.sigma_x_mm = r.positive("sigma_x_mm", c.sigma_x_mm);
    c.sigma_y_mm = r.positive("sigma_y_mm", c.sigma_y_mm);
    c.sigma_z_mm = r.positive("sigma_z_mm", c.sigma_z_mm);
    c.sigma_yaw = r.positive("sigma_yaw_deg", c.sigma_yaw / kDegToRad) * kDegToRad;
    c.accel_mm_s2 = r.positive("accel_mm_s2", c.accel_mm_s2);
    c.yaw_accel_rad_s2 = r.positive("yaw_accel_deg_s2", c.yaw_accel_rad_s2 / kDegToRad) * kDegToRad;
    c.heading_yaw_accel_rad_s2 =
        r.positive("heading_yaw_accel_deg_s2", c.heading_yaw_accel_rad_s2 / kDegToRad) * kDegToRad;
    c.gate_chi2 = r.positive("gate_chi2", c.gate_chi2);
    c.confirm_updates = static_cast<int>(r.integer("confirm_updates", c.confirm_updates, 1));
    c.reinit_after_rejects =
        static_cast<int>(r.integer("reinit_after_rejects", c.reinit_after_rejects, 1));
    c.max_tilt = r.nonNegative("max_tilt_deg", c.max_tilt / kDegToRad) * kDegToRad;
    if (c.max_tilt >= M_PI)
      throw InputError(source, r.field("max_tilt_deg"), "expected below 180 (0 = off)");
    c.tilted_position_only = r.boolean("tilted_position_only", c.tilted_position_only);
    c.tilted_sigma_scale = r.positive("tilted_sigma_scale", c.tilted_sigma_scale);
    c.position_gate_chi2 = r.positive("position_gate_chi2", c.position_gate_chi2);
    r.rejectUnknown();
  }
  top.rejectUnknown();
  {
    const DockingThresholds& d = s.thresholds;
    if (d.approach_hold_periods > 0 && !(d.tracker.enabled && d.coast_on_prediction))
      throw InputError(source, "docking.approach_hold_periods",
                       "expected the tracker enabled with coast_on_prediction (the hold coasts "
                       "on the track's prediction)");
  }
  s.thresholds.timeout_s = s.timeout_s;
  s.thresholds.tracker.camera_x_mm = s.T_vehicle_left.translation().x();
  s.thresholds.tracker.camera_y_mm = s.T_vehicle_left.translation().y();
  return s;
}

DockingScenario readDockingScenario(const std::filesystem::path& path) {
  return parseDockingScenario(readJsonFile(path), path.string(), path.parent_path());
}

nlohmann::json dockingScenarioToJson(const DockingScenario& s) {
  const DockingThresholds& d = s.thresholds;
  const SeedPGains& k = s.controller.gains;
  nlohmann::json j;
  j["seed"] = s.seed;
  j["timing"] = {{"physics_rate_hz", s.physics_rate_hz},
                 {"frame_rate_hz", s.frame_rate_hz},
                 {"timeout_s", s.timeout_s},
                 {"control_latency_s", s.control_latency_s}};
  j["vehicle"] = {
      {"start",
       {{"position_mm", vec(s.start.p_world_m * 1000.0)}, {"yaw_deg", s.start.yaw / kDegToRad}}},
      {"water_density_kg_m3", s.water_density_kg_m3},
      {"thruster_supply_v", s.thruster_supply_v},
      {"thruster_deadband_v", s.thruster_deadband_v},
      {"thrust_noise_fraction", s.thrust_noise_fraction},
      {"yaw_moment_arm_m", s.yaw_moment_arm_m},
      {"pool_limits", s.pool_limits},
      {"half_extent_mm", vec(s.vehicle_half_extent_mm)}};
  if (s.navigation.depth.enabled)
    j["vehicle"]["depth_sensor"] = {{"enabled", true},
                                    {"noise_mm", s.navigation.depth.noise_mm},
                                    {"bias_mm", s.navigation.depth.bias_mm},
                                    {"resolution_mm", s.navigation.depth.resolution_mm}};
  if (s.navigation.heading.enabled) {
    const HeadingSensorConfig& h = s.navigation.heading;
    j["vehicle"]["heading_sensor"] = {{"enabled", true},
                                      {"noise_deg", h.noise_rad / kDegToRad},
                                      {"drift_deg_per_sqrt_s", h.drift_rad_per_sqrt_s / kDegToRad},
                                      {"rate_noise_deg_s", h.rate_noise_radps / kDegToRad}};
  }
  j["camera"] = {{"R_vehicle_left", rowMajor(s.T_vehicle_left.linear())},
                 {"t_vehicle_left_mm", vec(s.T_vehicle_left.translation())},
                 {"calibration", s.render.calibration},
                 {"noise", s.render.camera_noise}};
  nlohmann::json leds = nlohmann::json::object();
  for (const auto& [color, ma] : s.render.led_current_ma) leds[color] = ma;
  j["marker"] = {{"position_mm", vec(s.p_world_marker)},
                 {"facing_yaw_deg", s.marker_facing_yaw / kDegToRad},
                 {"model", s.render.marker_model},
                 {"led_current_ma", leds}};
  if (!s.render.led_schedule.empty()) {
    nlohmann::json schedule = nlohmann::json::array();
    for (const LedCurrentStep& step : s.render.led_schedule) {
      nlohmann::json c = nlohmann::json::object();
      for (const auto& [color, ma] : step.led_current_ma) c[color] = ma;
      schedule.push_back({{"below_lux", step.below_lux}, {"led_current_ma", c}});
    }
    j["marker"]["led_schedule"] = schedule;
  }
  j["water"] = {{"current_mps", vec(s.current_world_mps)},
                {"turbidity_ftu", s.turbidity_ftu},
                {"illuminance_lux", s.illuminance_lux}};
  if (!s.illuminance_schedule.empty()) {
    nlohmann::json schedule = nlohmann::json::array();
    for (const IlluminanceStep& step : s.illuminance_schedule)
      schedule.push_back({{"from_s", step.from_s}, {"lux", step.lux}});
    j["water"]["illuminance_schedule"] = schedule;
  }
  j["estimator"] = {{"generations_per_frame", s.generations_per_frame},
                    {"population", s.render.population},
                    {"predict_motion", s.render.predict_motion},
                    {"blob_consistency", s.render.blob_consistency},
                    {"axis_contrast_search", s.render.axis_contrast_search}};
  j["pool"] = {
      {"size_mm", vec(s.render.pool_size_mm)},
      {"surface_origin_mm", {s.render.surface_origin_mm.x(), s.render.surface_origin_mm.y()}}};
  j["controller"] = {
      {"yaw_measure", s.controller.yaw_measure == YawMeasure::kEps3 ? "eps3" : "yaw"},
      {"gains",
       {{"x_v_per_mm", k.x_v_per_mm},
        {"yaw_v", k.yaw_v},
        {"z_v_per_mm", k.z_v_per_mm},
        {"y_v_per_mm", k.y_v_per_mm}}},
      {"derivative_gains",
       {{"x_v_s_per_mm", s.controller.derivative_gains.x_v_s_per_mm},
        {"yaw_v_s", s.controller.derivative_gains.yaw_v_s},
        {"z_v_s_per_mm", s.controller.derivative_gains.z_v_s_per_mm},
        {"y_v_s_per_mm", s.controller.derivative_gains.y_v_s_per_mm}}},
      {"integral_gains",
       {{"x_v_per_mm_s", s.controller.integral_gains.x_v_per_mm_s},
        {"z_v_per_mm_s", s.controller.integral_gains.z_v_per_mm_s},
        {"y_v_per_mm_s", s.controller.integral_gains.y_v_per_mm_s}}},
      {"integral_limit_v", s.controller.integral_limit_v},
      {"integral_band_mm", s.controller.integral_band_mm},
      {"rate_filter_time_s", s.controller.rate_filter_time_s},
      {"command_limit_v",
       {s.controller.command_limit_v[0], s.controller.command_limit_v[1],
        s.controller.command_limit_v[2], s.controller.command_limit_v[3]}},
      {"R_marker_dock", rowMajor(s.R_marker_dock)}};
  j["docking"] = {{"detect_fitness", d.detect_fitness},
                  {"servo_x_mm", d.servo_setpoint.x},
                  {"servo_y_mm", d.servo_setpoint.y},
                  {"servo_z_mm", d.servo_setpoint.z},
                  {"servo_yaw_deg", d.servo_setpoint.yaw / kDegToRad},
                  {"align_tolerance_x_mm", d.align_tolerance_x_mm},
                  {"align_tolerance_y_mm", d.align_tolerance_y_mm},
                  {"align_tolerance_z_mm", d.align_tolerance_z_mm},
                  {"align_tolerance_yaw_deg", d.align_tolerance_yaw / kDegToRad},
                  {"align_periods", d.align_periods},
                  {"approach_start_x_mm", d.approach_start_x_mm},
                  {"approach_end_x_mm", d.approach_end_x_mm},
                  {"approach_speed_mm_s", d.approach_speed_mm_s},
                  {"servo_ramp_mm_s", d.servo_ramp_mm_s},
                  {"docked_tolerance_x_mm", d.docked_tolerance_x_mm},
                  {"docked_periods", d.docked_periods},
                  {"missed_periods_to_lose", d.missed_periods_to_lose},
                  {"lost_hold_s", d.lost_hold_s},
                  {"search_yaw_offset_v", d.search_yaw_offset_v},
                  {"search_surge_offset_v", d.search_surge_offset_v},
                  {"search_creep_s", d.search_creep_s},
                  {"search_creep_ramp_after_s", d.search_creep_ramp_after_s},
                  {"search_creep_ramp_v_per_s", d.search_creep_ramp_v_per_s},
                  {"search_creep_max_v", d.search_creep_max_v},
                  {"search_brake_fitness", d.search_brake_fitness},
                  {"search_brake_hold_s", d.search_brake_hold_s},
                  {"search_candidate_fitness", d.search_candidate_fitness},
                  {"search_candidate_hold_s", d.search_candidate_hold_s},
                  {"search_candidate_surge_v", d.search_candidate_surge_v},
                  {"search_candidate_close_mm", d.search_candidate_close_mm},
                  {"search_creep_facing_deg", d.search_creep_facing / kDegToRad},
                  {"search_heading_hold_v_per_rad", d.search_heading_hold_v_per_rad},
                  {"search_sweep_deg", d.search_sweep / kDegToRad},
                  {"search_sweep_period_s", d.search_sweep_period_s},
                  {"search_sweep_after_creep", d.search_sweep_after_creep},
                  {"gate_position_mm", d.gate_position_mm},
                  {"gate_speed_mm_s", d.gate_speed_mm_s},
                  {"gate_yaw_deg", d.gate_yaw / kDegToRad},
                  {"gate_yaw_rate_deg_s", d.gate_yaw_rate / kDegToRad},
                  {"estimate_filter_time_s", d.estimate_filter_time_s},
                  {"yaw_filter_time_s", d.yaw_filter_time_s},
                  {"coast_on_prediction", d.coast_on_prediction},
                  {"depth_hold_v_per_mm", d.depth_hold_v_per_mm},
                  {"approach_hold_periods", d.approach_hold_periods},
                  {"approach_resume_s", d.approach_resume_s}};
  if (d.has_search_heading) j["docking"]["search_heading_deg"] = d.search_heading / kDegToRad;
  j["docking"]["tolerance"] = {{"x_mm", s.dock_tolerance.x_mm},
                               {"y_mm", s.dock_tolerance.y_mm},
                               {"z_mm", s.dock_tolerance.z_mm},
                               {"yaw_deg", s.dock_tolerance.yaw / kDegToRad}};
  if (d.tracker.enabled) {
    const RelativePoseTrackerConfig& c = d.tracker;
    j["tracker"] = {{"enabled", true},
                    {"reference_range_mm", c.reference_range_mm},
                    {"sigma_x_mm", c.sigma_x_mm},
                    {"sigma_y_mm", c.sigma_y_mm},
                    {"sigma_z_mm", c.sigma_z_mm},
                    {"sigma_yaw_deg", c.sigma_yaw / kDegToRad},
                    {"accel_mm_s2", c.accel_mm_s2},
                    {"yaw_accel_deg_s2", c.yaw_accel_rad_s2 / kDegToRad},
                    {"heading_yaw_accel_deg_s2", c.heading_yaw_accel_rad_s2 / kDegToRad},
                    {"gate_chi2", c.gate_chi2},
                    {"confirm_updates", c.confirm_updates},
                    {"reinit_after_rejects", c.reinit_after_rejects},
                    {"max_tilt_deg", c.max_tilt / kDegToRad},
                    {"tilted_position_only", c.tilted_position_only},
                    {"tilted_sigma_scale", c.tilted_sigma_scale},
                    {"position_gate_chi2", c.position_gate_chi2}};
  }
  return j;
}

}  // namespace vdock
