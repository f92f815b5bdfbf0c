#pragma once
// Camera pose from pixel correspondences: undistort, solve (DLT or SQPnP), then refine
// on the reprojection error with Levenberg-Marquardt. The pipeline vdock uses for
// connector keypoints; the solvers themselves live in pnp_dlt.h and pnp_sqpnp.h.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camera/pinhole_camera.h"

namespace vdock {

enum class PnpSolver {
  kDlt,    // seed 003's solver, >= 6 non-coplanar points
  kSqpnp,  // >= 3 points, planar or not
};

struct CameraPoseEstimate {
  Eigen::Isometry3d T_cam_obj = Eigen::Isometry3d::Identity();
  double rms_px = 0.0;  // RMS reprojection error after refinement
};

// Returns 1 and fills *estimate, or 0 when the solver fails (too few or degenerate points).
int estimateCameraPose(const PinholeCamera& camera, const std::vector<Eigen::Vector2d>& uv,
                       const std::vector<Eigen::Vector3d>& p_obj, PnpSolver solver,
                       CameraPoseEstimate* estimate, bool refine = true);

}  // namespace vdock
