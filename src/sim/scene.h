#pragma once
// A simulated pool scene: the pool, the marker, the stereo rig on its vehicle, the
// water, the light, the camera settings and the frames of a sequence.
//
// World frame: origin at the centre of the pool floor, x along the pool's length,
// y across it, z up; the water surface is the plane z = pool.size_mm.z(). Poses are
// T_world_x (x into world), mm and rad. A scene file is YAML (see readScene and
// docs/simulator.md); every field has a default, so `{}` is a valid scene: the seed
// marker 600 mm in front of the built-in rig in clear water under 1280 lx.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camera/stereo_rig.h"
#include "target/marker_model.h"

namespace vdock::sim {

// Albedo (0..1 per channel, B G R order is NOT used: the order is R, G, B) of a
// surface, optionally a square tiling with grout lines of another albedo.
struct SurfaceFinish {
  Eigen::Vector3d albedo_rgb = Eigen::Vector3d(0.7, 0.75, 0.8);
  double tile_mm = 0.0;  // 0 = plain
  double grout_mm = 4.0;
  Eigen::Vector3d grout_rgb = Eigen::Vector3d(0.3, 0.3, 0.3);
};

struct Pool {
  Eigen::Vector3d size_mm = Eigen::Vector3d(4000, 2500, 1500);  // x, y, water depth
  SurfaceFinish floor{Eigen::Vector3d(0.6, 0.65, 0.7), 150.0, 4.0,
                      Eigen::Vector3d(0.35, 0.35, 0.35)};
  SurfaceFinish walls{Eigen::Vector3d(0.55, 0.65, 0.75), 0.0, 4.0,
                      Eigen::Vector3d(0.35, 0.35, 0.35)};
};

// An object in the pool that is not the marker (a pipe, a rock): sphere or box.
struct ClutterObject {
  enum class Shape { kSphere, kBox } shape = Shape::kSphere;
  Eigen::Vector3d center_world_mm = Eigen::Vector3d::Zero();
  double radius_mm = 100.0;                                  // sphere
  Eigen::Vector3d size_mm = Eigen::Vector3d(200, 200, 200);  // box, axis-aligned in world
  Eigen::Vector3d albedo_rgb = Eigen::Vector3d(0.4, 0.4, 0.4);
};

// An AprilTag printed on the marker box's face toward the camera (its -z face: for the
// seed marker the face at marker z = 0), centred on that face, its bitmap's columns
// along marker x and rows along marker y, so that the tag frame of AprilTag's pose
// (x right, y down, z into the tag) is the marker frame shifted to the face centre.
// size_mm is AprilTag's tag size: the edge of the black square (8 of the 10 cells of a
// tag36h11 bitmap); the white border around it is printed too.
struct MarkerTag {
  std::string family = "tag36h11";  // the only family the renderer knows
  int id = 0;
  double size_mm = 50.0;
  double black_albedo = 0.04, white_albedo = 0.85;  // matte print: estimates
};

struct Water {
  double turbidity_ftu = 0.0;
};

// A lamp on the vehicle, at the left camera's origin, pointing along its optical axis.
struct VehicleLamp {
  double flux_lm = 0.0;  // 0 = no lamp
  double beam_half_angle_deg = 30.0;
};

struct Light {
  double ambient_lux = 1280.0;  // illuminance just below the water surface, from above
  // LED current per marker colour name (mA, 0..16 as in seed 002). Colours not
  // listed are off.
  std::vector<std::pair<std::string, double>> led_current_ma = {
      {"red", 7.0}, {"green", 11.0}, {"blue", 2.0}};
  VehicleLamp lamp;
};

struct CameraSettings {
  bool auto_exposure = true;
  double exposure_ms = 10.0;  // fixed exposure, or auto exposure's first guess
  double gain = 1.0;          // fixed analog gain (auto exposure may raise it)
  bool noise = true;
  uint64_t seed = 1;
};

// One frame of a sequence: where the rig and the marker are in the world.
struct FramePoses {
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_marker = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_left_marker() const { return T_world_left.inverse() * T_world_marker; }
};

struct Scene {
  Pool pool;
  MarkerModel marker = seedMarker();
  std::string marker_source = "seed";  // "seed" or the marker.json path
  Eigen::Vector3d marker_box_albedo_rgb = Eigen::Vector3d(0.35, 0.35, 0.38);
  std::optional<MarkerTag> marker_tag;  // none by default
  StereoRig rig;                        // calibration
  std::string rig_source = "builtin";   // "builtin" or the stereo.yaml path
  Water water;
  Light light;
  CameraSettings camera;
  std::vector<ClutterObject> clutter;
  std::vector<FramePoses> frames;  // at least one
};

// The built-in stereo calibration: 640x480, fx = fy = 700 px, principal point near
// the centre, baseline 120 mm along x, small barrel distortion, a slight toe-in.
StereoRig builtinStereoRig();

// The default rig pose: left camera 700 mm below the surface near one end of the
// pool, looking horizontally along +x.
Eigen::Isometry3d defaultRigPoseWorld(const Pool& pool);

// The rotation of a frame that looks along world +x with image x to world -y and
// image y to world -z (cameras and the marker use it: the identity T_left_marker
// rotation means the marker faces the camera).
Eigen::Matrix3d lookingAlongWorldX();

// The tag's frame in the marker frame (a translation to the box face's centre).
Eigen::Isometry3d T_marker_tag(const MarkerModel& marker);

// Parses a scene file. Relative paths inside it (marker, calibration) are taken
// relative to the scene file's folder. Throws InputError naming the file and the
// field (dotted path, e.g. "water.turbidity_ftu") for unknown keys, wrong types,
// out-of-range values (negative turbidity, currents outside 0..16 mA, ...), NaN
// poses and a marker behind the camera in any frame.
Scene readScene(const std::filesystem::path& path);

// Same from text; `source` names it in errors, `base_dir` resolves relative paths.
Scene parseScene(const std::string& yaml_text, const std::string& source,
                 const std::filesystem::path& base_dir);

// Checks the scene's frames (finite poses, marker in front of the left camera);
// throws InputError naming `source` and the frame field.
void validateFrames(const Scene& scene, const std::string& source);

}  // namespace vdock::sim
