#pragma once
// The fitness landscape around a pose: F, F_hue and F_Bd (marker_fitness.h) on a grid
// over two coordinates of the pose, the other four held at the centre pose's. Seed 002
// (Fig. 13 (II)) plots F over the x-y plane around the marker and reads the pose off the
// peak (its Table III); a second peak of the landscape is how a confident wrong pose
// looks, so the same map serves diagnosis.
//
// Coordinates of a pose T_left_marker (left camera frame, OpenCV axes: x right, y down,
// z forward):
//   x, y, z           its translation, mm;
//   yaw, pitch, roll  the Z-Y-X Euler angles of its rotation, R = Rz(yaw) Ry(pitch) Rx(roll)
//                     (geometry/se3.h; the scene files' ypr_deg), deg;
//   turn a-b          the rotation about the axis through the centres of spheres a and b
//                     (directed from a to b, right-handed; both centres stay where they
//                     are), deg, 0 at the centre pose.
// The grid point at offsets (du, dv) from the centre is built in this order: the Euler
// offsets added to the centre's angles (the others kept), then the turn about the
// axis through the two spheres where that pose puts them, then the translation offsets
// added. Each axis has offsets k * step for |k * step| <= half_range, so the centre is a
// grid point and an axis has 2 floor(half_range / step) + 1 values.
//
// Cost: one MarkerFitness::evaluate per grid point (a few hundred byte loads, no
// allocation), one Euler-to-matrix and one axis-angle per point only when those axes are
// mapped; a 101 x 101 map is ~10^4 evaluations (bench/fitness_map_benchmark.cc).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimate/rmga/marker_fitness.h"
#include "target/marker_model.h"

namespace vdock {

struct PoseAxis {
  enum class Kind { kX, kY, kZ, kYaw, kPitch, kRoll, kTurn };
  Kind kind = Kind::kX;
  int sphere_a = -1, sphere_b = -1;  // kTurn: the spheres the axis runs through
  std::string name = "x";            // as written on the command line: "x", "yaw", "red-green"

  bool isAngle() const { return kind >= Kind::kYaw; }
  const char* unit() const { return isAngle() ? "deg" : "mm"; }
  // The map.csv column: "x_mm", "yaw_deg", "turn_red_green_deg".
  std::string columnName() const;
  // For a figure: "x [mm]", "yaw [deg]", "turn about red-green [deg]".
  std::string label() const;
  bool operator==(const PoseAxis& o) const {
    return kind == o.kind &&
           (kind != Kind::kTurn || (sphere_a == o.sphere_a && sphere_b == o.sphere_b));
  }
};

// "x", "y", "z", "yaw", "pitch", "roll", or "A-B" with A and B two different spheres of
// `model` named by colour ("red-green") or by 0-based index ("0-1"; a colour name names
// the first sphere of that colour). Throws InputError(source, "", ...) listing what it
// accepts otherwise.
PoseAxis parsePoseAxis(const std::string& text, const MarkerModel& model,
                       const std::string& source);
// "u,v": two different axes as above.
std::array<PoseAxis, 2> parsePoseAxisPair(const std::string& text, const MarkerModel& model,
                                          const std::string& source);

// T's coordinate on `axis` taken alone (mm or deg): its translation, its Euler angle
// unwrapped to within 180 deg of the centre's, or (a turn) the twist of T's rotation
// relative to the centre's about the sphere axis where the centre puts it, in (-180, 180].
double poseCoordinate(const PoseAxis& axis, const MarkerModel& model,
                      const Eigen::Isometry3d& T_centre, const Eigen::Isometry3d& T);

struct FitnessMapSpec {
  Eigen::Isometry3d T_centre = Eigen::Isometry3d::Identity();  // T_left_marker
  std::array<PoseAxis, 2> axes;
  std::array<double, 2> half_range = {50.0, 50.0};  // mm or deg, per axis
  std::array<double, 2> step = {1.0, 1.0};          // mm or deg, per axis
  // At most this many values per axis (a guard against a step typed in the wrong unit).
  static constexpr int kMaxValuesPerAxis = 2001;

  // Values on axis k (2 floor(half_range / step) + 1).
  int count(int k) const;
  // False with *field ("axes", "half_range", "step" or "T_centre") and *error saying
  // what was wrong: equal axes, a turn naming spheres the model lacks, a half range or
  // step not finite and > 0, a step above twice the half range, more than
  // kMaxValuesPerAxis values, a centre pose that is not a rigid transform.
  bool isValid(const MarkerModel& model, std::string* field, std::string* error) const;
};

// The pose at offsets (du, dv) (mm or deg) from the centre, built as described above.
Eigen::Isometry3d fitnessMapPose(const FitnessMapSpec& spec, const MarkerModel& model, double du,
                                 double dv);

// Where T lies on the map's two axes (to mark the estimator's or the true pose): the
// inverse of fitnessMapPose for poses on the grid's plane, as coordinates (centre + offset;
// a turn: its offset). Two axes of one kind: poseCoordinate() of each. A turn and a
// translation: the twist, then the translation read after undoing the turn (which moves
// the marker origin unless it lies on the sphere axis). A turn and an Euler angle (whose
// rotations do not commute): the turn that, undone, leaves a rotation closest to the
// grid's (a whole turn in 1 degree steps, then a golden-section search), then the angle
// of what remains. A pose off the plane (other coordinates than the centre's) is so
// projected onto it.
Eigen::Vector2d fitnessMapCoordinates(const FitnessMapSpec& spec, const MarkerModel& model,
                                      const Eigen::Isometry3d& T);

struct FitnessMap {
  FitnessMapSpec spec;
  // Offsets from the centre (mm or deg) of the columns (axis 0) and rows (axis 1).
  std::vector<double> du, dv;
  // The axes' coordinates of the columns and rows (fitnessMapCoordinates): centre + offset
  // (the turn: the offset).
  std::vector<double> u, v;
  // Row-major: values[j * du.size() + i] at (du[i], dv[j]).
  std::vector<FitnessValue> values;
  // The highest F on the grid. Where several points share it exactly (the fitness is a
  // mean of 8-bit labels sampled at whole pixels, so a plateau is common near a clean
  // match), the point of the plateau nearest the plateau's mean position in grid steps.
  int peak_i = 0, peak_j = 0;
  FitnessValue peak;
  Eigen::Isometry3d T_peak = Eigen::Isometry3d::Identity();

  const FitnessValue& at(int i, int j) const { return values[j * du.size() + i]; }
};

// Evaluates F on spec's grid. `fitness` must have its frame set (setFrame) and be built
// on the same model as `model`; spec must be valid (throws std::invalid_argument
// otherwise, with isValid's message).
FitnessMap computeFitnessMap(const MarkerFitness& fitness, const FitnessMapSpec& spec);

}  // namespace vdock
