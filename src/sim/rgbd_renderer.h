#pragma once
// RGB-D simulation of the refuelling connector on a tank face as an eye-in-hand RealSense
// D435i sees it: an 8-bit BGR colour image and a 16-bit depth image in mm aligned to it
// (0 = no data), both by exact ray casting of the scene (connector frame:
// target/connector_model.h; camera: OpenCV frame, the colour intrinsics for both). Depth
// carries Intel's RMS noise model (Z^2 subpixel / (f b)), 1 mm quantisation, range limits,
// occlusion and dark-surface holes, flying pixels and the left invalid band; light is
// ambient plus a point light with cast shadows. Every random draw comes from the seed: same
// inputs and seed, same images. Scene, sensor and cost in full: docs/simulator.md,
// "sim/rgbd_renderer.h".

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "target/connector_model.h"

namespace vdock {

// How one surface reflects: Blinn-Phong [Blinn1977] (diffuse albedo, a white highlight of weight
// `specular` and exponent `shininess`), its IR albedo for the depth imager and how much of
// the ambient light reaches it (1 = all).
struct SurfaceLook {
  Eigen::Vector3d bgr = Eigen::Vector3d::Constant(0.5);  // diffuse albedo, BGR, 0..1
  double specular = 0.0;
  double shininess = 40.0;  // > 0
  double ir_albedo = 0.5;   // 0..1
  double ambient_occlusion = 1.0;
};

// A mark on the tank face, in the connector frame (mm, the face plane): a rectangle of
// half sizes (half_length along `axis`, half_width across) round `center`, painted with
// `bgr`: a decal (wide) or a scratch (a few tenths of a mm wide, long).
struct TankMark {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  // unit
  double half_length = 10.0, half_width = 5.0;
  Eigen::Vector3d bgr = Eigen::Vector3d::Ones();
};

// The look of the scene. The defaults are the renderer's fixed look, which every
// experiment renders; `vdock train-detector` draws others (sim/rgbd_randomization.h).
//  - rim: its albedo times (1 - rim_grain + rim_grain * n(r)), n a lathe-like radial
//    value noise in 0..1; where a worn mask (noise above 1 - rim_wear) is set, rim_worn;
//  - tank face: albedo times (tank_base + tank_mottle * mottle(x / scale, y / scale) +
//    tank_grain * (grain - 0.5)), the mottle stretched along x by tank_brush (0 = round
//    blobs, 1 = streaks 40 times longer than wide), dark seams of width 1.5 mm every
//    tank_panel_pitch_mm (0 = none), spots, then the marks.
struct ConnectorAppearance {
  SurfaceLook rim{{0.80, 0.80, 0.82}, 0.25, 40.0, 0.6, 1.0};
  double rim_grain = 0.05;
  double rim_wear = 0.0;  // 0..1, fraction of the rim worn to rim_worn
  SurfaceLook rim_worn{{0.55, 0.55, 0.57}, 0.3, 40.0, 0.45, 1.0};
  SurfaceLook outer_wall{{0.50, 0.50, 0.52}, 0.15, 40.0, 0.45, 1.0};
  SurfaceLook bore{{0.09, 0.09, 0.10}, 0.05, 40.0, 0.12, 0.35};
  SurfaceLook slot{{0.12, 0.12, 0.13}, 0.05, 40.0, 0.15, 0.35};
  SurfaceLook tank{{0.36, 0.44, 0.38}, 0.02, 40.0, 0.5, 1.0};
  double tank_base = 0.78, tank_mottle = 0.4, tank_mottle_scale_mm = 30.0, tank_grain = 0.08;
  double tank_brush = 0.0;           // 0..1
  double tank_panel_pitch_mm = 0.0;  // 0 = no seams
  // Spots (rust, dirt): where a value noise of tank_spot_scale_mm exceeds
  // 1 - tank_spot_fraction, the face has tank_spot_bgr (0 = none).
  double tank_spot_fraction = 0.0;
  double tank_spot_scale_mm = 8.0;
  Eigen::Vector3d tank_spot_bgr{0.10, 0.20, 0.45};
  std::vector<TankMark> marks;
};

struct ConnectorScene {
  ConnectorModel connector;
  ConnectorAppearance appearance;
  Eigen::Isometry3d T_camera_connector = Eigen::Isometry3d::Identity();
  double tank_face_offset_mm = 30.0;  // the connector stands this far out of the tank face
  double bore_floor_mm = 45.0;        // depth of the valve face inside the bore
  double tank_face_half_size_mm = 450.0;
  uint64_t texture_seed = 1;  // paint and metal texture
};

struct RgbdSensorModel {
  PinholeCamera color;
  double baseline_mm = 50.0;
  double depth_focal_px = 382.6;  // D435 depth imager at 640x480
  double depth_cx_px = 319.0;
  double subpixel = 0.08;
  double min_range_mm = 170.0;
  double max_range_mm = 4000.0;
  double dark_albedo = 0.2;            // IR albedo below which depth drops out
  double edge_jump_mm = 8.0;           // depth step that makes a pixel a depth-edge pixel
  double edge_hole_probability = 0.5;  // else the edge pixel is a flying pixel

  double depthNoiseRmsMm(double z_mm) const {
    return z_mm * z_mm * subpixel / (depth_focal_px * baseline_mm);
  }
};

// The D435i colour camera at 640x480 or 1280x720 (factory figures of reference.md).
PinholeCamera d435iColorCamera(int width = 640);
RgbdSensorModel d435iSensor(int width = 640);

struct Lighting {
  double level = 1.0;    // 0.15 dim ... 2 bright
  double ambient = 0.3;  // fraction of the level that reaches every surface
  Eigen::Vector3d light_camera_mm{60.0, -90.0, 0.0};  // point light beside the camera
};

// Surfaces of the scene, as written to RgbdFrame::surface.
enum class ConnectorSurface : uint8_t {
  kNone = 0,
  kTankFace,
  kOuterWall,
  kRim,
  kBoreWall,
  kBoreFloor,
  kSlotFloor,
  kSlotWall,
};

struct RgbdFrame {
  cv::Mat color;    // CV_8UC3, BGR
  cv::Mat depth;    // CV_16UC1, mm, 0 = no data
  cv::Mat surface;  // CV_8UC1, ConnectorSurface of each pixel centre (ground truth)
  Eigen::Isometry3d T_camera_connector = Eigen::Isometry3d::Identity();  // ground truth
};

class RgbdRenderer {
 public:
  explicit RgbdRenderer(const RgbdSensorModel& sensor);

  const RgbdSensorModel& sensor() const { return sensor_; }

  RgbdFrame render(const ConnectorScene& scene, const Lighting& lighting, uint64_t seed) const;

 private:
  RgbdSensorModel sensor_;
  std::vector<Eigen::Vector3f> rays_;  // (x, y, 1) through each pixel centre, row-major
};

}  // namespace vdock
