// `vdock handeye --poses FILE --method tcp-touch|park|tsai`: hand-eye calibration from
// a pose-list file (estimate/hand_eye_pose_list.h), printed as one JSON object.

#include <iostream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "core/error.h"
#include "core/pose_json.h"
#include "estimate/hand_eye_motions.h"
#include "estimate/hand_eye_park_martin.h"
#include "estimate/hand_eye_pose_list.h"
#include "estimate/hand_eye_tcp_touch.h"
#include "estimate/hand_eye_tsai.h"

namespace vdock::app {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

struct HandEyeArgs {
  std::string poses;
  std::string method = "park";
  double min_rotation_deg = 10.0;
  double max_angle_mismatch_deg = 2.0;
};

nlohmann::json runTcpTouch(const HandEyeArgs& args, const HandEyePoseList& list) {
  Eigen::Isometry3d T_base_camera;
  double rms = 0.0;
  if (handEyeTcpTouch(list.p_camera_touch, list.p_base_touch, &T_base_camera, &rms) == 0)
    throw InputError(args.poses, "touches", "expected at least 3 non-collinear point pairs");
  nlohmann::json out = {{"method", "tcp-touch"},
                        {"points", list.p_camera_touch.size()},
                        {"T_base_camera", poseToJson(T_base_camera)},
                        {"rms_mm", rms}};
  if (list.T_base_flange_at_touch)
    out["T_flange_camera"] = poseToJson(list.T_base_flange_at_touch->inverse() * T_base_camera);
  return out;
}

nlohmann::json runAxXb(const HandEyeArgs& args, const HandEyePoseList& list) {
  HandEyeMotionOptions options;
  options.min_rotation = args.min_rotation_deg * kRadPerDeg;
  options.max_angle_mismatch = args.max_angle_mismatch_deg * kRadPerDeg;
  std::vector<HandEyeMotion> motions;
  const int n = handEyeMotionPairs(list.T_base_flange, list.T_camera_target, &motions, options);
  Eigen::Isometry3d X;
  const int found =
      args.method == "park" ? handEyeParkMartin(motions, &X) : handEyeTsai(motions, &X);
  if (found == 0)
    throw InputError(args.poses, "stations",
                     std::to_string(n) +
                         " motion pairs rotate by >= " + std::to_string(args.min_rotation_deg) +
                         " deg with consistent angles; need >= 2 about non-parallel axes");
  double rot_rms = 0.0, t_rms = 0.0;
  handEyeResidual(motions, X, &rot_rms, &t_rms);
  return {{"method", args.method},
          {"stations", list.T_base_flange.size()},
          {"motions_used", n},
          {"T_flange_camera", poseToJson(X)},
          {"residual_rotation_deg_rms", rot_rms / kRadPerDeg},
          {"residual_translation_mm_rms", t_rms}};
}

const CommandRegistration kHandEye("handeye", [](CLI::App& root) {
  auto* cmd = root.add_subcommand("handeye", "Hand-eye calibration from a pose-list file");
  auto args = std::make_shared<HandEyeArgs>();
  cmd->add_option("--poses", args->poses, "pose list (JSON)")->required();
  cmd->add_option("--method", args->method, "tcp-touch | park | tsai")
      ->check(CLI::IsMember({"tcp-touch", "park", "tsai"}));
  cmd->add_option("--min-rotation-deg", args->min_rotation_deg,
                  "drop motion pairs rotating less than this");
  cmd->add_option("--max-angle-mismatch-deg", args->max_angle_mismatch_deg,
                  "drop motion pairs whose flange and camera rotation angles differ more");
  cmd->callback([args] {
    const HandEyePoseList list = readHandEyePoseList(args->poses);
    const nlohmann::json out =
        args->method == "tcp-touch" ? runTcpTouch(*args, list) : runAxXb(*args, list);
    std::cout << out.dump() << "\n";
  });
});

}  // namespace
}  // namespace vdock::app
