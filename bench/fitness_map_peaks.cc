// Where the fitness map's peak lies against the truth on rendered pairs (not a benchmark:
// the figures behind docs/fitness_map.md, "Where the peak lies"). For 4 poses at 500-650 mm,
// 2 camera-noise draws, day (1280 lx) and night (80 lx), clear water, the seed's LED
// currents: the peak of a 121 x 121 map (0.5 mm or 0.5 deg steps, +-30 around the truth;
// depth +-60 mm) over x-y, depth-x, yaw-pitch and pitch-turn about red-green, printed as
// the peak less the truth on each axis, with F at the peak and at the truth.
// Run: build/bench/fitness_map_peaks

#include <cstdio>
#include <string>

#include "estimate/rmga/fitness_map.h"
#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

int main() {
  using namespace vdock;
  const double kDeg = M_PI / 180.0;
  sim::Scene scene = sim::parseScene("", "fitness map peaks", ".");
  sim::StereoRenderer renderer(scene);
  const ColorClassifier classifier(scene.marker.colors);
  const double poses[][6] = {{70, 15, 610, 10, -12, 6},
                             {60, 0, 600, 0, 0, 0},
                             {40, -20, 650, -15, 10, -5},
                             {100, 30, 500, 5, 20, 0}};
  std::printf("lux,pose_xyz_mm,draw,axes,peak_F,truth_F,peak_minus_truth_u,peak_minus_truth_v\n");
  for (const double lux : {1280.0, 80.0}) {
    sim::Light light = scene.light;
    light.ambient_lux = lux;
    renderer.setLight(light);
    for (const auto& q : poses) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = rotationFromYawPitchRoll(q[3] * kDeg, q[4] * kDeg, q[5] * kDeg);
      T.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
      for (int draw = 0; draw < 2; ++draw) {
        const sim::RenderedPair pair = renderer.render(scene.frames[0].T_world_left, T, draw);
        LabelMap left, right;
        computeLabelMap(pair.left, classifier, {}, &left);
        computeLabelMap(pair.right, classifier, {}, &right);
        MarkerFitness fitness(scene.rig, scene.marker);
        fitness.setFrame(&left, &right);
        for (const char* axes : {"x,y", "z,x", "yaw,pitch", "pitch,red-green"}) {
          FitnessMapSpec spec;
          spec.axes = parsePoseAxisPair(axes, scene.marker, "axes");
          spec.T_centre = T;
          spec.half_range = {std::string(axes) == "z,x" ? 60.0 : 30.0, 30.0};
          spec.step = {0.5, 0.5};
          const FitnessMap map = computeFitnessMap(fitness, spec);
          const Eigen::Vector2d t = fitnessMapCoordinates(spec, scene.marker, T);
          std::printf("%.0f,%.0f %.0f %.0f,%d,\"%s\",%.4f,%.4f,%+.1f,%+.1f\n", lux, q[0], q[1],
                      q[2], draw, axes, map.peak.total, fitness.evaluate(T).total,
                      map.u[map.peak_i] - t[0], map.v[map.peak_j] - t[1]);
        }
      }
    }
  }
}
