// `vdock experiment verify-truth --images DIR --out OUT [--rim-centres on|off]`: the
// verification stage at the true pose of every frame of image sets
// (experiment/verification_at_truth.h). Writes views.csv (a row per sphere view: where
// the truth puts it, where it was located, its sigma, the frame's verdict and reason)
// and summary.json; prints the summary.

#include <cctype>
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "core/error.h"
#include "core/json_file.h"
#include "experiment/verification_at_truth.h"

namespace vdock::app {
namespace {

void runVerifyTruth(const std::string& images, const std::string& out_dir, bool rim) {
  VerificationOptions o;
  o.rim_centres = rim;
  const auto frames = experiment::verifyAtTruth(experiment::readStereoImageSets(images), o);
  const std::filesystem::path out(out_dir);
  std::filesystem::create_directories(out);
  std::ostringstream csv;
  csv << "set,frame,ftu,lighting,leds,verified,sphere,right,expected,partial,located,by_rim,"
         "by_chromaticity,by_place,significance,colour,radius_px,truth_u,truth_v,found_u,found_v,"
         "sigma_px,rim_radius_px,reason\n";
  std::map<std::string, int> reasons;
  for (const auto& f : frames) {
    if (!f.result.verified) {
      // The reason's kind: its words, every figure as N, up to the first bracket.
      std::string kind;
      for (char c : f.result.reason.substr(0, f.result.reason.find(" (")))
        if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.')
          kind += c;
        else if (kind.empty() || kind.back() != 'N')
          kind += 'N';
      reasons[kind]++;
    }
    for (const auto& v : f.result.views)
      csv << f.set << "," << f.id << "," << f.ftu << "," << f.lighting << ","
          << (f.leds ? "on" : "off") << "," << f.result.verified << "," << v.sphere << ","
          << v.right << "," << v.expected << "," << v.partial << "," << v.located << "," << v.by_rim
          << "," << v.by_chromaticity << "," << v.by_place << "," << v.significance << ","
          << v.colour << "," << v.radius_px << "," << v.predicted.x() << "," << v.predicted.y()
          << "," << v.found.x() << "," << v.found.y() << "," << v.sigma_px << "," << v.rim_radius_px
          << "," << csvField(f.result.reason) << "\n";
  }
  writeTextFile(out / "views.csv", csv.str());
  const auto s = experiment::summariseTruthVerification(frames);
  nlohmann::json reasons_json = nlohmann::json::object();
  for (const auto& [k, n] : reasons) reasons_json[k] = n;
  const nlohmann::json summary = {{"images", images},
                                  {"rim_centres", rim},
                                  {"frames", s.frames},
                                  {"verified_at_truth", s.verified},
                                  {"views_located", s.located},
                                  {"offset_radii_median", s.offset_radii_median},
                                  {"offset_radii_p90", s.offset_radii_p90},
                                  {"normalised_offset_median", s.normalised_median},
                                  {"normalised_offset_p95", s.normalised_p95},
                                  {"refusals", reasons_json}};
  writeJsonFile(out / "summary.json", summary);
  std::cout << summary.dump(2) << "\n";
}

const ExperimentRegistration kVerifyTruth("verify-truth", [](CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand(
      "verify-truth",
      "The verification stage at the true pose of every frame of image sets: refusals of "
      "right poses, located centres against the truth");
  auto images = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto rim = std::make_shared<std::string>("on");
  cmd->add_option("--images", *images, "an image set folder, or a folder of sets")->required();
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_option("--rim-centres", *rim, "locate on the rims (on, default) or the contrast (off)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->callback([=] { runVerifyTruth(*images, *out, *rim == "on"); });
});

}  // namespace
}  // namespace vdock::app
