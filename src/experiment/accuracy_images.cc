#include "experiment/accuracy_images.h"

#include <memory>
#include <sstream>

#include "core/error.h"
#include "estimate/blob_estimator.h"
#include "estimate/rmga/rmga_estimator.h"
#include "io/image_source.h"

namespace vdock::experiment {

namespace {

std::unique_ptr<MarkerPoseEstimator> makeEstimator(const std::string& method,
                                                   const StereoImageSet& set,
                                                   const ImageAccuracyOptions& o) {
  if (method == "rmga") {
    RmgaOptions ro;
    ro.search.budget_ms = o.budget_ms;
    if (o.budget_ms <= 0) ro.search.generations = o.generations;
    ro.search.seed = o.seed;
    ro.verify = o.verify;
    return std::make_unique<RmgaEstimator>(set.rig, set.marker, ro);
  }
  if (method == "blobs") return std::make_unique<BlobEstimator>(set.rig, set.marker);
  throw InputError("--methods", "", "unknown method '" + method + "' (expected rmga, blobs)");
}

}  // namespace

std::vector<AccuracyRow> runAccuracyOnImages(
    const std::vector<StereoImageSet>& sets, const ImageAccuracyOptions& o,
    const std::function<void(int, int, const std::string&)>& progress,
    const std::vector<int>* frames,
    const std::function<void(int, const std::vector<AccuracyRow>&)>& frame) {
  int total = 0, done = 0, f = -1;
  for (const auto& s : sets) total += static_cast<int>(s.frames.size());
  if (frames) total = static_cast<int>(frames->size());
  size_t next = 0;  // in `frames`
  std::vector<AccuracyRow> rows;
  for (const auto& set : sets) {
    std::vector<std::unique_ptr<MarkerPoseEstimator>> estimators;
    for (size_t i = 0; i < set.frames.size(); ++i) {
      ++f;
      if (frames && (next >= frames->size() || (*frames)[next] != f)) continue;
      ++next;
      if (estimators.empty())
        for (const auto& m : o.methods) estimators.push_back(makeEstimator(m, set, o));
      const size_t first_row = rows.size();
      const StereoSetFrame& fr = set.frames[i];
      const cv::Mat left = readSetImage(fr.left, set.rig.left);
      const cv::Mat right = readSetImage(fr.right, set.rig.right);
      std::ostringstream line;
      line << set.name << "/" << fr.id << " " << fr.ftu << " FTU " << fr.lighting << " LEDs "
           << (fr.leds ? "on" : "off") << ":";
      for (size_t m = 0; m < estimators.size(); ++m) {
        estimators[m]->reset();
        const PoseEstimate e = estimators[m]->estimate(left, right);
        AccuracyRow r;
        r.method = o.methods[m];
        r.set = set.name;
        r.frame_id = fr.id;
        r.lighting = fr.lighting;
        r.ftu = fr.ftu;
        r.lux = fr.lux;
        r.leds = fr.leds;
        r.pose_index = static_cast<int>(i);
        scoreEstimate(e, fr.T_left_marker, o.detection_limit_mm, &r);
        line << " " << r.method << " "
             << (r.detected   ? "ok"
                 : r.reported ? "WRONG"
                              : "not detected")
             << " (" << static_cast<int>(r.position_error_mm) << " mm)";
        rows.push_back(r);
      }
      ++done;
      if (progress) progress(done, total, line.str());
      if (frame)
        frame(f, std::vector<AccuracyRow>(rows.begin() + static_cast<long>(first_row), rows.end()));
    }
  }
  return rows;
}

}  // namespace vdock::experiment
