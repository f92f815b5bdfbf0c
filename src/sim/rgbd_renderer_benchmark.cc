#include <benchmark/benchmark.h>

#include "geometry/se3.h"
#include "sim/rgbd_renderer.h"

namespace vdock {
namespace {

void BM_RenderConnectorRgbd640(benchmark::State& state) {
  const RgbdRenderer renderer(d435iSensor(static_cast<int>(state.range(0))));
  ConnectorScene scene;
  scene.T_camera_connector.linear() = rotationFromYawPitchRoll(0.1, 0.05, -0.04);
  scene.T_camera_connector.translation() = Eigen::Vector3d(20, -10, 400);
  uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene, Lighting{}, seed++));
}
BENCHMARK(BM_RenderConnectorRgbd640)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vdock
BENCHMARK_MAIN();
