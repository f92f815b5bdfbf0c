// Exactness check for renderer speed work: renders a fixed set of scenes and poses and
// prints one FNV-1a hash per scene over the left and right 8-bit images (sensor noise
// on) and their float radiance images, then one hash over everything. A change meant to
// be exact must leave every line identical (compare the output of two builds with diff).
//
// Scenes: 0 / 40 FTU x 1280 / 80 lx x lamp off / 800 lm x plain / tiled walls, the
// seed marker with its LEDs, a printed tag on the box in half of them and a clutter
// sphere and box in the other half; per scene 7 poses: the marker at 350, 600 and
// 1500 mm, turned 35 deg, half out of the image, the rig looking up at the surface,
// and the rig looking down at the floor.
//
//   build/bench/render_hash            (prints 16 scene lines and a total)

#include <cstdint>
#include <cstdio>

#include <opencv2/core.hpp>

#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace {

uint64_t fnv1a(const cv::Mat& m, uint64_t h) {
  CV_Assert(m.isContinuous());
  const auto* p = m.ptr<uint8_t>();
  const size_t n = m.total() * m.elemSize();
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

Eigen::Isometry3d markerAt(double x_mm, double y_mm, double z_mm, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).matrix();
  T.translation() = Eigen::Vector3d(x_mm, y_mm, z_mm);
  return T;
}

}  // namespace

int main() {
  using namespace vdock;
  using namespace vdock::sim;
  cv::setNumThreads(1);
  uint64_t total = 0xcbf29ce484222325ull;
  int scene_index = 0;
  for (const double ftu : {0.0, 40.0})
    for (const double lux : {1280.0, 80.0})
      for (const double lamp_lm : {0.0, 800.0})
        for (const bool tiled_walls : {false, true}) {
          Scene scene = parseScene("", "render_hash", ".");
          scene.water.turbidity_ftu = ftu;
          scene.light.ambient_lux = lux;
          scene.light.lamp.flux_lm = lamp_lm;
          if (tiled_walls) scene.pool.walls.tile_mm = 200.0;
          if (scene_index % 2 == 0) {
            scene.marker_tag = MarkerTag{};
          } else {
            const Eigen::Vector3d rig = defaultRigPoseWorld(scene.pool).translation();
            ClutterObject sphere;
            sphere.center_world_mm = rig + Eigen::Vector3d(900, 350, -150);
            sphere.radius_mm = 120;
            ClutterObject box;
            box.shape = ClutterObject::Shape::kBox;
            box.center_world_mm = rig + Eigen::Vector3d(1300, -450, 200);
            scene.clutter = {sphere, box};
          }
          StereoRenderer renderer(scene);
          RenderSwitches sw;
          sw.keep_radiance = true;
          renderer.setSwitches(sw);
          const Eigen::Isometry3d T_world_left = defaultRigPoseWorld(scene.pool);
          Eigen::Isometry3d up = T_world_left, down = T_world_left;
          // Pitch the rig about its x axis (image y down: a negative angle looks up).
          up.linear() =
              T_world_left.linear() * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitX()).matrix();
          down.linear() =
              T_world_left.linear() * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()).matrix();
          const std::pair<Eigen::Isometry3d, Eigen::Isometry3d> poses[] = {
              {T_world_left, markerAt(0, 0, 350, 0)},
              {T_world_left, markerAt(20, -10, 600, 5)},
              {T_world_left, markerAt(-60, 40, 1500, -10)},
              {T_world_left, markerAt(40, 20, 700, 35)},
              {T_world_left, markerAt(330, 0, 800, 0)},
              {up, markerAt(0, 0, 900, 0)},
              {down, markerAt(0, 50, 800, 0)},
          };
          uint64_t h = 0xcbf29ce484222325ull;
          uint64_t frame = 0;
          for (const auto& [T_wl, T_lm] : poses) {
            const RenderedPair p = renderer.render(T_wl, T_lm, frame++);
            for (const cv::Mat* m : {&p.left, &p.right, &p.left_radiance, &p.right_radiance})
              h = fnv1a(*m, h);
          }
          std::printf("scene %2d  %2.0f FTU %4.0f lx lamp %3.0f lm %s: %016llx\n", scene_index, ftu,
                      lux, lamp_lm, tiled_walls ? "tiled" : "plain",
                      static_cast<unsigned long long>(h));
          total = (total ^ h) * 0x100000001b3ull;
          ++scene_index;
        }
  std::printf("total: %016llx\n", static_cast<unsigned long long>(total));
  return 0;
}
