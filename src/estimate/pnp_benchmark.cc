// Time per call and success rate of vdock's PnP pipelines against cv::solvePnP on the
// same problems: n non-coplanar points in a 120 mm box, 300-600 mm from a D435 colour
// camera (640 x 480, mild distortion), pixel noise 0.5 px. Success: rotation error
// below 1 deg and translation error below 10 mm against the generating pose.

#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>

#include "estimate/camera_pose_from_points.h"
#include "geometry/se3.h"

namespace vdock {
namespace {

struct Problem {
  Eigen::Isometry3d T_cam_obj;
  std::vector<Eigen::Vector3d> p_obj;
  std::vector<Eigen::Vector2d> uv;
  std::vector<cv::Point3d> obj_cv;
  std::vector<cv::Point2d> img_cv;
};

PinholeCamera camera() {
  Eigen::Matrix3d K;
  K << 613.8, 0, 317.1, 0, 613.8, 248.8, 0, 0, 1;
  Distortion D;
  D.coeffs = {0.08, -0.15, 0.001, -0.0005, 0.05, 0, 0, 0};
  return PinholeCamera(640, 480, K, D);
}

std::vector<Problem> makeProblems(int n, double noise_px) {
  const PinholeCamera cam = camera();
  std::mt19937_64 rng(1000 + n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Problem> problems(500);
  for (auto& pr : problems) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    pr.T_cam_obj = Eigen::Isometry3d::Identity();
    pr.T_cam_obj.linear() = Eigen::AngleAxisd(0.5 * u(rng), axis).toRotationMatrix();
    pr.T_cam_obj.translation() << 40 * u(rng), 40 * u(rng), 450 + 150 * u(rng);
    while (static_cast<int>(pr.p_obj.size()) < n) {
      const Eigen::Vector3d p(60 * u(rng), 60 * u(rng), 60 * u(rng));
      const Eigen::Vector2d uv = cam.project(pr.T_cam_obj * p);
      if (!cam.inImage(uv)) continue;
      const Eigen::Vector2d noisy = uv + noise_px * Eigen::Vector2d(g(rng), g(rng));
      pr.p_obj.push_back(p);
      pr.uv.push_back(noisy);
      pr.obj_cv.emplace_back(p.x(), p.y(), p.z());
      pr.img_cv.emplace_back(noisy.x(), noisy.y());
    }
  }
  return problems;
}

bool success(const Eigen::Isometry3d& T, const Eigen::Isometry3d& truth) {
  return T.matrix().allFinite() && rotationAngleBetween(T, truth) < M_PI / 180.0 &&
         (T.translation() - truth.translation()).norm() < 10.0;
}

void runOurs(benchmark::State& state, PnpSolver solver) {
  const PinholeCamera cam = camera();
  const auto problems = makeProblems(static_cast<int>(state.range(0)), 0.5);
  size_t i = 0;
  long ok = 0, calls = 0;
  for (auto _ : state) {
    const Problem& pr = problems[i];
    CameraPoseEstimate est;
    const int n = estimateCameraPose(cam, pr.uv, pr.p_obj, solver, &est);
    benchmark::DoNotOptimize(est);
    ok += n == 1 && success(est.T_cam_obj, pr.T_cam_obj);
    ++calls;
    i = (i + 1) % problems.size();
  }
  state.counters["success_rate"] = double(ok) / double(calls);
}

void runOpenCv(benchmark::State& state, int flags) {
  const PinholeCamera cam = camera();
  const auto problems = makeProblems(static_cast<int>(state.range(0)), 0.5);
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << cam.fx(), 0, cam.cx(), 0, cam.fy(), cam.cy(), 0, 0, 1);
  cv::Mat D(1, 8, CV_64F);
  for (int k = 0; k < 8; ++k) D.at<double>(k) = cam.distortion().coeffs[k];
  size_t i = 0;
  long ok = 0, calls = 0;
  for (auto _ : state) {
    const Problem& pr = problems[i];
    cv::Mat rvec, tvec;
    bool found = false;
    try {
      found = cv::solvePnP(pr.obj_cv, pr.img_cv, K, D, rvec, tvec, false, flags);
    } catch (const cv::Exception&) {
    }
    ++calls;
    i = (i + 1) % problems.size();
    if (!found) continue;
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) T.linear()(a, b) = R(a, b);
      T.translation()[a] = tvec.at<double>(a);
    }
    ok += success(T, pr.T_cam_obj);
  }
  state.counters["success_rate"] = double(ok) / double(calls);
}

void BM_VdockDltLm(benchmark::State& s) { runOurs(s, PnpSolver::kDlt); }
void BM_VdockSqpnpLm(benchmark::State& s) { runOurs(s, PnpSolver::kSqpnp); }
void BM_CvEpnp(benchmark::State& s) { runOpenCv(s, cv::SOLVEPNP_EPNP); }
void BM_CvSqpnp(benchmark::State& s) { runOpenCv(s, cv::SOLVEPNP_SQPNP); }
void BM_CvIterative(benchmark::State& s) { runOpenCv(s, cv::SOLVEPNP_ITERATIVE); }
BENCHMARK(BM_VdockDltLm)->Arg(6)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VdockSqpnpLm)->Arg(6)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvEpnp)->Arg(6)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvSqpnp)->Arg(6)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvIterative)->Arg(6)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vdock

BENCHMARK_MAIN();
