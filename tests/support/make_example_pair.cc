// Writes the example stereo pair shipped under data/example/ (until the simulator's
// `vdock render` replaces it): stereo.yaml, marker.json, L.png, R.png, truth.json.
// Usage: make_example_pair OUT_DIR

#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "camera/stereo_rig.h"
#include "core/json_file.h"
#include "geometry/se3.h"
#include "support/synthetic_stereo.h"
#include "target/marker_model.h"

int main(int argc, char** argv) {
  using namespace vdock;
  if (argc != 2) {
    std::cerr << "usage: make_example_pair OUT_DIR\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  const Eigen::Isometry3d truth =
      makePose(Eigen::Quaterniond(rotationFromYawPitchRoll(0.12, -0.08, 0.05)), {35, -20, 620});
  testing::SyntheticOptions o;
  o.seed = 2026;
  const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
  writeStereoRig(out / "stereo.yaml", rig);
  writeMarkerModel(out / "marker.json", model);
  cv::imwrite((out / "L.png").string(), left);
  cv::imwrite((out / "R.png").string(), right);
  const Eigen::Quaterniond q(Eigen::Matrix3d(truth.linear()));
  writeJsonFile(out / "truth.json",
                {{"T_left_marker",
                  {{"position_mm",
                    {truth.translation().x(), truth.translation().y(), truth.translation().z()}},
                   {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}}},
                 {"generator", "tests/support/make_example_pair (synthetic painter, seed 2026)"}});
  return 0;
}
