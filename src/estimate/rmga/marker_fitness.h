#pragma once
// The model-based matching fitness of seeds 000/002, for the stereo pair.
//
// Each sphere of the marker, posed by T_left_marker, is projected into both images:
// its centre through the full camera model (distortion included) and its radius as
// rho = f r / sqrt(d^2 - r^2) (d the centre's distance; exact on the optical axis,
// within a few per cent over a 60 degree field). A fixed pattern of sample points is
// laid over the projected disk:
//   inside:  the centre, 6 points at 0.45 rho, 10 points at 0.8 rho (17 points);
//   outside: 12 points on a ring at 1.35 rho.
// For a label channel m (the sphere's colour class, or brightness), the sphere-view
// score is S = max(0, mean_inside(m) - mean_outside(m)) in [0, 1]: a colour blob
// filling the disk and absent from the ring gives 1. Samples outside the image read 0.
// F_hue and F_Bd are the means of S over every sphere and both images, so each lies in
// [0, 1], and F = F_hue + F_Bd - F_hue F_Bd (seed 002, eq. 1): 1 is a perfect match.
//
// Samples read the nearest pixel: this is the GA's hot loop (no allocation, a few
// hundred byte loads per pose). The pattern is precomputed per camera as pixel-index
// offsets for projected radii in steps of 1/4 px up to 160 px, so a sample is one add
// and one load; the centre is rounded to the nearest pixel. Sub-pixel accuracy is the
// refiners' job.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "camera/stereo_rig.h"
#include "target/marker_model.h"
#include "vision/label_map.h"

namespace vdock {

struct FitnessValue {
  double total = 0.0;
  double hue = 0.0;
  double brightness = 0.0;
};

inline double combineFitness(double hue, double brightness) {
  return hue + brightness - hue * brightness;
}

class MarkerFitness {
 public:
  MarkerFitness(const StereoRig& rig, const MarkerModel& model);

  // The label maps to score against; they must outlive the calls to evaluate().
  void setFrame(const LabelMap* left, const LabelMap* right);

  FitnessValue evaluate(const Eigen::Matrix3d& R_left_marker,
                        const Eigen::Vector3d& t_left_marker) const;
  FitnessValue evaluate(const Eigen::Isometry3d& T_left_marker) const {
    return evaluate(T_left_marker.linear(), T_left_marker.translation());
  }

  // Per sphere-view scores (left views first) for diagnostics, the refiner and the
  // estimator's observability check; `visible` (optional): the fraction of each view's
  // inner samples that fall inside the image (0 = outside, or behind the camera).
  void sphereScores(const Eigen::Isometry3d& T_left_marker, std::vector<double>* hue,
                    std::vector<double>* brightness, std::vector<double>* visible = nullptr) const;

  const StereoRig& rig() const { return rig_; }
  const MarkerModel& model() const { return model_; }

 private:
  // Projection constants of one camera, unpacked for the hot loop.
  struct ViewCamera {
    double fx, fy, skew, cx, cy;
    double k[8];
    bool distorted;
    int width, height;
    // offsets[(step * kPatternPoints) + i]: pixel-index offset of sample i at radius
    // step / 4 px; inner points first.
    std::vector<int32_t> offsets;
  };
  static constexpr int kRadiusStepsPerPixel = 4;
  static constexpr int kMaxPatternRadiusPx = 160;
  void scoreSphere(const ViewCamera& cam, const LabelMap& map, const Eigen::Vector3d& p,
                   int channel, double radius, double* hue, double* bright, double* visible) const;
  void buildOffsets(ViewCamera* cam) const;

  StereoRig rig_;
  MarkerModel model_;
  ViewCamera cam_left_{}, cam_right_{};
  Eigen::Matrix3d R_right_left_;
  Eigen::Vector3d t_right_left_;
  const LabelMap* left_ = nullptr;
  const LabelMap* right_ = nullptr;
  std::vector<float> inner_x_, inner_y_, outer_x_, outer_y_;
};

}  // namespace vdock
