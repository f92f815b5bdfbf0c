#include "sim/scene.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/error.h"
#include "geometry/se3.h"

namespace vdock::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A YAML map node with the dotted path that names it in errors, which rejects keys
// it does not know.
class Field {
 public:
  Field(cv::FileNode node, std::string path, const std::string& source)
      : node_(std::move(node)), path_(std::move(path)), source_(source) {}

  bool has(const std::string& key) const {
    if (!node_.isMap()) return false;
    const cv::FileNode n = node_[key];
    return !n.empty() && !n.isNone();
  }
  Field at(const std::string& key) const { return Field(node_[key], name(key), source_); }
  const cv::FileNode& node() const { return node_; }
  const std::string& path() const { return path_; }
  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(source_, path_, what); }

  void requireMap(std::initializer_list<const char*> allowed) const {
    if (!node_.isMap()) fail("expected a map");
    const std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const std::string& k : node_.keys()) {
      if (!ok.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw InputError(source_, name(k), "unknown field (expected one of: " + list + ")");
      }
    }
  }

  double number() const {
    if (!node_.isInt() && !node_.isReal()) {
      // OpenCV reads .nan / nan as a string; report it as not finite.
      fail("expected a finite number");
    }
    const double v =
        node_.isInt() ? static_cast<double>(static_cast<int>(node_)) : static_cast<double>(node_);
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
  }
  double number(double lo, double hi) const {
    const double v = number();
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "expected a value in [" << lo << ", " << hi << "], got " << v;
      fail(os.str());
    }
    return v;
  }
  std::string text() const {
    if (!node_.isString()) fail("expected a string");
    return static_cast<std::string>(node_);
  }
  bool boolean() const {
    if (node_.isInt()) return static_cast<int>(node_) != 0;
    const std::string s = text();
    if (s == "true" || s == "on" || s == "yes") return true;
    if (s == "false" || s == "off" || s == "no") return false;
    fail("expected true or false");
  }
  Field item(int i) const {
    return Field(node_[i], path_ + "[" + std::to_string(i) + "]", source_);
  }
  Eigen::Vector3d vector3(double lo = -1e12, double hi = 1e12) const {
    if (!node_.isSeq() || node_.size() != 3) fail("expected a list of three numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = item(i).number(lo, hi);
    return v;
  }

 private:
  cv::FileNode node_;
  std::string path_;
  const std::string& source_;
};

// {position_mm: [x, y, z], ypr_deg: [yaw, pitch, roll]} or
// {position_mm: [...], quaternion_wxyz: [w, x, y, z]}; rotation defaults to `R0`.
Eigen::Isometry3d readPose(const Field& f, const Eigen::Matrix3d& R0) {
  f.requireMap({"position_mm", "ypr_deg", "quaternion_wxyz"});
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R0;
  if (f.has("position_mm")) T.translation() = f.at("position_mm").vector3();
  if (f.has("ypr_deg") && f.has("quaternion_wxyz"))
    f.fail("give either ypr_deg or quaternion_wxyz, not both");
  if (f.has("ypr_deg")) {
    const Eigen::Vector3d ypr = f.at("ypr_deg").vector3() * kDeg;
    T.linear() = R0 * rotationFromYawPitchRoll(ypr[0], ypr[1], ypr[2]);
  }
  if (f.has("quaternion_wxyz")) {
    const Field q = f.at("quaternion_wxyz");
    if (!q.node().isSeq() || q.node().size() != 4) q.fail("expected [w, x, y, z]");
    double c[4];
    for (int i = 0; i < 4; ++i) c[i] = q.item(i).number();
    const Eigen::Quaterniond qq(c[0], c[1], c[2], c[3]);
    if (std::abs(qq.norm() - 1.0) > 1e-3) q.fail("expected a unit quaternion");
    T.linear() = qq.normalized().toRotationMatrix();
  }
  return T;
}

SurfaceFinish readFinish(const Field& f, SurfaceFinish s) {
  f.requireMap({"albedo_rgb", "tile_mm", "grout_mm", "grout_rgb"});
  if (f.has("albedo_rgb")) s.albedo_rgb = f.at("albedo_rgb").vector3(0.0, 1.0);
  if (f.has("tile_mm")) s.tile_mm = f.at("tile_mm").number(0.0, 1e5);
  if (f.has("grout_mm")) s.grout_mm = f.at("grout_mm").number(0.0, 1e4);
  if (f.has("grout_rgb")) s.grout_rgb = f.at("grout_rgb").vector3(0.0, 1.0);
  return s;
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : base / path;
}

}  // namespace

Eigen::Matrix3d lookingAlongWorldX() {
  Eigen::Matrix3d R;
  // Columns: the frame's x, y, z axes in world coordinates.
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  return R;
}

StereoRig builtinStereoRig() {
  Eigen::Matrix3d K;
  K << 700.0, 0.0, 321.5, 0.0, 700.0, 238.5, 0.0, 0.0, 1.0;
  Distortion dl, dr;
  dl.coeffs = {-0.08, 0.02, 0.0005, -0.0003, 0.0, 0, 0, 0};
  dr.coeffs = {-0.07, 0.015, -0.0004, 0.0002, 0.0, 0, 0, 0};
  Eigen::Matrix3d K2 = K;
  K2(0, 0) = 702.0;
  K2(1, 1) = 701.0;
  K2(0, 2) = 318.0;
  K2(1, 2) = 241.0;
  StereoRig rig;
  rig.left = PinholeCamera(640, 480, K, dl);
  rig.right = PinholeCamera(640, 480, K2, dr);
  // Right camera 120 mm to the right of the left one, toed in by 0.3 deg.
  Eigen::Isometry3d T_left_right = Eigen::Isometry3d::Identity();
  T_left_right.linear() = rotationFromYawPitchRoll(0.001, -0.3 * kDeg, 0.0005);
  T_left_right.translation() = Eigen::Vector3d(120.0, 0.4, -0.6);
  rig.T_right_left = T_left_right.inverse();
  return rig;
}

Eigen::Isometry3d defaultRigPoseWorld(const Pool& pool) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = lookingAlongWorldX();
  T.translation() = Eigen::Vector3d(-0.5 * pool.size_mm.x() + 800.0, 0.0, pool.size_mm.z() - 700.0);
  return T;
}

void validateFrames(const Scene& scene, const std::string& source) {
  if (scene.frames.empty()) throw InputError(source, "frames", "no frames");
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    const std::string f = "frames[" + std::to_string(i) + "]";
    const FramePoses& fp = scene.frames[i];
    if (!isValidPose(fp.T_world_left, 1e-6)) throw InputError(source, f + ".rig", "invalid pose");
    if (!isValidPose(fp.T_world_marker, 1e-6))
      throw InputError(source, f + ".marker", "invalid pose");
    const Eigen::Isometry3d T_lm = fp.T_left_marker();
    const Eigen::Isometry3d T_rm = scene.rig.T_right_left * T_lm;
    for (const auto& s : scene.marker.spheres) {
      const double zl = (T_lm * s.center_mm).z(), zr = (T_rm * s.center_mm).z();
      if (zl < s.radius_mm + 50.0 || zr < s.radius_mm + 50.0)
        throw InputError(source, f + ".T_left_marker",
                         "marker behind (or within 50 mm of) the camera: sphere centre at z = " +
                             std::to_string(std::min(zl, zr)) + " mm");
    }
  }
}

Eigen::Isometry3d T_marker_tag(const MarkerModel& marker) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (marker.box)
    T.translation() = marker.box->center_mm - Eigen::Vector3d(0, 0, 0.5 * marker.box->size_mm.z());
  return T;
}

Scene parseScene(const std::string& yaml_text, const std::string& source,
                 const std::filesystem::path& base_dir) {
  std::string text = yaml_text;
  if (text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n" + text;
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw InputError(source, "", "not valid YAML (OpenCV parser: " + e.err + ")");
  }
  if (!fs.isOpened()) throw InputError(source, "", "not valid YAML");
  Scene scene;
  const Field root(fs.root(), "", source);
  if (root.node().empty() || root.node().isNone()) {
    // An empty file: all defaults.
  } else {
    root.requireMap(
        {"pool", "marker", "rig", "water", "light", "camera", "clutter", "frames", "trajectory"});
  }

  if (root.has("pool")) {
    const Field p = root.at("pool");
    p.requireMap({"size_mm", "floor", "walls"});
    if (p.has("size_mm")) scene.pool.size_mm = p.at("size_mm").vector3(500.0, 1e6);
    if (p.has("floor")) scene.pool.floor = readFinish(p.at("floor"), scene.pool.floor);
    if (p.has("walls")) scene.pool.walls = readFinish(p.at("walls"), scene.pool.walls);
  }

  Eigen::Isometry3d T_world_marker_default = Eigen::Isometry3d::Identity();
  bool marker_pose_given = false;
  if (root.has("marker")) {
    const Field m = root.at("marker");
    m.requireMap({"model", "pose_world", "box_albedo_rgb", "apriltag"});
    if (m.has("model")) {
      const std::string model = m.at("model").text();
      if (model != "seed") {
        const auto path = resolve(base_dir, model);
        scene.marker = readMarkerModel(path);
        scene.marker_source = path.string();
      }
    }
    if (m.has("pose_world")) {
      T_world_marker_default = readPose(m.at("pose_world"), lookingAlongWorldX());
      marker_pose_given = true;
    }
    if (m.has("box_albedo_rgb")) scene.marker_box_albedo_rgb = m.at("box_albedo_rgb").vector3(0, 1);
    if (m.has("apriltag")) {
      const Field t = m.at("apriltag");
      t.requireMap({"family", "id", "size_mm"});
      MarkerTag tag;
      if (t.has("family")) {
        tag.family = t.at("family").text();
        if (tag.family != "tag36h11") t.at("family").fail("only tag36h11 is supported");
      }
      if (t.has("id")) {
        const double id = t.at("id").number(0, 586);
        if (id != std::floor(id)) t.at("id").fail("expected an integer tag id");
        tag.id = static_cast<int>(id);
      }
      if (t.has("size_mm")) tag.size_mm = t.at("size_mm").number(1, 1e4);
      if (!scene.marker.box) m.fail("apriltag needs a marker with a box");
      const double full = tag.size_mm * 10.0 / 8.0;
      if (full > scene.marker.box->size_mm.x() + 1e-9 ||
          full > scene.marker.box->size_mm.y() + 1e-9)
        t.at("size_mm").fail("the tag with its white border is larger than the box face");
      scene.marker_tag = tag;
    }
  }

  scene.rig = builtinStereoRig();
  Eigen::Isometry3d T_world_left_default = defaultRigPoseWorld(scene.pool);
  if (root.has("rig")) {
    const Field r = root.at("rig");
    r.requireMap({"calibration", "pose_world", "vehicle_pose_world", "T_vehicle_left"});
    if (r.has("calibration")) {
      const std::string c = r.at("calibration").text();
      if (c != "builtin") {
        const auto path = resolve(base_dir, c);
        scene.rig = readStereoRig(path);
        scene.rig_source = path.string();
      }
    }
    if (r.has("pose_world") && r.has("vehicle_pose_world"))
      r.fail("give either pose_world or vehicle_pose_world (+ T_vehicle_left), not both");
    if (r.has("pose_world"))
      T_world_left_default = readPose(r.at("pose_world"), lookingAlongWorldX());
    if (r.has("vehicle_pose_world")) {
      // Vehicle frame: x forward, y right (starboard), z down.
      Eigen::Matrix3d R_vehicle;
      R_vehicle.col(0) = Eigen::Vector3d(1, 0, 0);
      R_vehicle.col(1) = Eigen::Vector3d(0, -1, 0);
      R_vehicle.col(2) = Eigen::Vector3d(0, 0, -1);
      const Eigen::Isometry3d T_world_vehicle = readPose(r.at("vehicle_pose_world"), R_vehicle);
      // Default camera mount: looking forward, image x to the vehicle's right.
      Eigen::Matrix3d R_vl;
      R_vl.col(0) = Eigen::Vector3d(0, 1, 0);
      R_vl.col(1) = Eigen::Vector3d(0, 0, 1);
      R_vl.col(2) = Eigen::Vector3d(1, 0, 0);
      Eigen::Isometry3d T_vehicle_left = Eigen::Isometry3d::Identity();
      T_vehicle_left.linear() = R_vl;
      T_vehicle_left.translation() = Eigen::Vector3d(200, -60, 0);
      if (r.has("T_vehicle_left")) T_vehicle_left = readPose(r.at("T_vehicle_left"), R_vl);
      T_world_left_default = T_world_vehicle * T_vehicle_left;
    } else if (r.has("T_vehicle_left")) {
      r.at("T_vehicle_left").fail("needs vehicle_pose_world");
    }
  }
  if (!marker_pose_given) {
    // 600 mm in front of the left camera, facing it (the seeds' test distance).
    T_world_marker_default = T_world_left_default;
    T_world_marker_default.translation() +=
        T_world_left_default.linear() * Eigen::Vector3d(60, 0, 600);
  }

  if (root.has("water")) {
    const Field w = root.at("water");
    w.requireMap({"turbidity_ftu"});
    if (w.has("turbidity_ftu"))
      scene.water.turbidity_ftu = w.at("turbidity_ftu").number(0.0, 1000.0);
  }

  if (root.has("light")) {
    const Field l = root.at("light");
    l.requireMap({"ambient_lux", "leds_ma", "lamp"});
    if (l.has("ambient_lux")) scene.light.ambient_lux = l.at("ambient_lux").number(0.0, 200000.0);
    if (l.has("leds_ma")) {
      const Field leds = l.at("leds_ma");
      if (leds.node().isString() && leds.text() == "off") {
        scene.light.led_current_ma.clear();
      } else {
        if (!leds.node().isMap()) leds.fail("expected a map colour: current_mA, or off");
        scene.light.led_current_ma.clear();
        for (const std::string& k : leds.node().keys()) {
          if (scene.marker.colorIndex(k) < 0)
            throw InputError(source, leds.name(k), "the marker has no sphere of this colour");
          scene.light.led_current_ma.emplace_back(k, leds.at(k).number(0.0, 16.0));
        }
      }
    }
    if (l.has("lamp")) {
      const Field lamp = l.at("lamp");
      lamp.requireMap({"flux_lm", "beam_half_angle_deg"});
      if (lamp.has("flux_lm")) scene.light.lamp.flux_lm = lamp.at("flux_lm").number(0.0, 1e5);
      if (lamp.has("beam_half_angle_deg"))
        scene.light.lamp.beam_half_angle_deg = lamp.at("beam_half_angle_deg").number(1.0, 89.0);
    }
  }

  if (root.has("camera")) {
    const Field c = root.at("camera");
    c.requireMap({"exposure", "exposure_ms", "gain", "noise", "seed"});
    if (c.has("exposure")) {
      const std::string e = c.at("exposure").text();
      if (e == "auto")
        scene.camera.auto_exposure = true;
      else if (e == "fixed")
        scene.camera.auto_exposure = false;
      else
        c.at("exposure").fail("expected auto or fixed");
    }
    if (c.has("exposure_ms")) scene.camera.exposure_ms = c.at("exposure_ms").number(0.01, 1000.0);
    if (c.has("gain")) scene.camera.gain = c.at("gain").number(1.0, 64.0);
    if (c.has("noise")) scene.camera.noise = c.at("noise").boolean();
    if (c.has("seed")) scene.camera.seed = static_cast<uint64_t>(c.at("seed").number(0.0, 4e9));
  }

  if (root.has("clutter")) {
    const Field cl = root.at("clutter");
    if (!cl.node().isSeq()) cl.fail("expected a list of objects");
    for (int i = 0; i < static_cast<int>(cl.node().size()); ++i) {
      const Field o = cl.item(i);
      o.requireMap({"shape", "center_mm", "radius_mm", "size_mm", "albedo_rgb"});
      ClutterObject obj;
      const std::string shape = o.has("shape") ? o.at("shape").text() : "sphere";
      if (shape == "sphere")
        obj.shape = ClutterObject::Shape::kSphere;
      else if (shape == "box")
        obj.shape = ClutterObject::Shape::kBox;
      else
        o.at("shape").fail("expected sphere or box");
      if (!o.has("center_mm")) o.fail("missing center_mm");
      obj.center_world_mm = o.at("center_mm").vector3();
      if (o.has("radius_mm")) obj.radius_mm = o.at("radius_mm").number(1.0, 1e5);
      if (o.has("size_mm")) obj.size_mm = o.at("size_mm").vector3(1.0, 1e5);
      if (o.has("albedo_rgb")) obj.albedo_rgb = o.at("albedo_rgb").vector3(0.0, 1.0);
      scene.clutter.push_back(obj);
    }
  }

  // A frame: {rig: pose, marker: pose, T_left_marker: pose}; T_left_marker places the
  // marker relative to the frame's rig pose (its rotation defaults to facing the camera).
  const auto readFrame = [&](const Field& f) {
    f.requireMap({"rig", "marker", "T_left_marker"});
    FramePoses fp;
    fp.T_world_left =
        f.has("rig") ? readPose(f.at("rig"), lookingAlongWorldX()) : T_world_left_default;
    if (f.has("marker") && f.has("T_left_marker")) f.fail("give either marker or T_left_marker");
    fp.T_world_marker = T_world_marker_default;
    if (f.has("marker")) fp.T_world_marker = readPose(f.at("marker"), lookingAlongWorldX());
    if (f.has("T_left_marker"))
      fp.T_world_marker =
          fp.T_world_left * readPose(f.at("T_left_marker"), Eigen::Matrix3d::Identity());
    return fp;
  };
  if (root.has("frames") && root.has("trajectory")) root.fail("give either frames or trajectory");
  if (root.has("frames")) {
    const Field fr = root.at("frames");
    if (!fr.node().isSeq() || fr.node().size() == 0) fr.fail("expected a non-empty list of frames");
    for (int i = 0; i < static_cast<int>(fr.node().size()); ++i)
      scene.frames.push_back(readFrame(fr.item(i)));
  } else if (root.has("trajectory")) {
    // Linear interpolation (slerp for rotations) of rig and marker between two frames.
    const Field tr = root.at("trajectory");
    tr.requireMap({"count", "start", "end"});
    if (!tr.has("start") || !tr.has("end")) tr.fail("needs start and end frames");
    const int count = tr.has("count") ? static_cast<int>(tr.at("count").number(1, 100000)) : 10;
    const FramePoses a = readFrame(tr.at("start")), b = readFrame(tr.at("end"));
    for (int i = 0; i < count; ++i) {
      const double s = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
      const auto lerp = [s](const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
        const Eigen::Quaterniond qa(A.linear()), qb(B.linear());
        return makePose(qa.slerp(s, qb), (1 - s) * A.translation() + s * B.translation());
      };
      scene.frames.push_back(
          {lerp(a.T_world_left, b.T_world_left), lerp(a.T_world_marker, b.T_world_marker)});
    }
  } else {
    scene.frames.push_back({T_world_left_default, T_world_marker_default});
  }
  validateFrames(scene, source);
  return scene;
}

Scene readScene(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScene(ss.str(), path.string(), path.parent_path());
}

}  // namespace vdock::sim
