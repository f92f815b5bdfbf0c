#include "estimate/camera_pose_from_points.h"

#include <cmath>

#include "estimate/pnp_dlt.h"
#include "estimate/pnp_refine.h"
#include "estimate/pnp_sqpnp.h"

namespace vdock {

int estimateCameraPose(const PinholeCamera& camera, const std::vector<Eigen::Vector2d>& uv,
                       const std::vector<Eigen::Vector3d>& p_obj, PnpSolver solver,
                       CameraPoseEstimate* estimate, bool refine) {
  if (uv.size() != p_obj.size()) return 0;
  std::vector<Eigen::Vector2d> x_norm(uv.size());
  for (size_t i = 0; i < uv.size(); ++i) x_norm[i] = camera.pixelToNormalized(uv[i]);
  const int found = solver == PnpSolver::kDlt ? pnpDlt(x_norm, p_obj, &estimate->T_cam_obj)
                                              : pnpSqpnp(x_norm, p_obj, &estimate->T_cam_obj);
  if (found == 0) return 0;
  if (refine) {
    refinePnp(camera, uv, p_obj, &estimate->T_cam_obj, &estimate->rms_px);
  } else {
    Eigen::VectorXd r;
    pnpReprojectionResiduals(camera, uv, p_obj, estimate->T_cam_obj, &r);
    estimate->rms_px = std::sqrt(r.squaredNorm() / static_cast<double>(uv.size()));
  }
  return 1;
}

}  // namespace vdock
