// Geometry and constants of the Novint Falcon, and its two frames.
//
// Mechanism frame: libnifalcon's. Metres; x to the right and y up seen from the
// user, z the depth axis, growing as the grip is pulled toward the user. The
// workspace centre lies on the z axis near z = 0.12 m.
//
// Device frame: origin at the workspace centre, x toward the user, y to the
// right, z up (CHAI3D / Force Dimension convention). See device_R_mechanism.
#pragma once

#include <array>

#include "core/eigen_types.hpp"

namespace falconry::devices {

// Stamper (1997), "A Three Degree of Freedom Parallel Manipulator with Only
// Translational Degrees of Freedom", PhD thesis, Univ. of Maryland; the Falcon's
// numbers as measured for libnifalcon. Lengths in metres.
struct FalconGeometry {
  double a = 0.060;     // upper arm (motor link) length
  double b = 0.1025;    // parallelogram link length
  double c = 0.01443;   // platform offset along u
  double d = 0.01125;   // parallelogram half-width, base side
  double e = 0.01125;   // parallelogram half-width, platform side
  double f = -0.025;    // platform offset along v
  double r = 0.0400;    // base joint radius along u
  double s = -0.02309;  // base joint offset along v
  // angle of each arm's plane about the mechanism z axis
  std::array<double, 3> arm_angle_deg = {105.0, -15.0, -135.0};

  // encoder: 320 slots x 4 (quadrature) per motor revolution, a capstan of
  // 14.25 mm driving an arm drum of 110 mm; count 0 (the homing index) is an
  // arm angle of 35 degrees.
  double counts_per_motor_rev = 1280.0;
  double capstan_diameter_m = 0.01425;
  double drum_diameter_m = 0.110;
  double arm_angle_at_index_deg = 35.0;

  // Travel of each motor arm. Chosen, not measured: the kinematics alone allow
  // about -60 deg (inner reach limit on the axis) to 90 deg (arm in line with
  // the parallelogram); past vertical the arm would strike the body, and near
  // either end the mechanism is close to singular.
  double arm_travel_min_deg = -30.0;
  double arm_travel_max_deg = 85.0;
};

// An immutable Falcon description: the geometry plus what follows from it.
class FalconModel {
 public:
  explicit FalconModel(const FalconGeometry& geometry = FalconGeometry{});

  const FalconGeometry& geometry() const { return geometry_; }
  double cos_arm(int i) const { return cos_arm_[i]; }
  double sin_arm(int i) const { return sin_arm_[i]; }

  // arm angle change per encoder count
  double rad_per_count() const { return rad_per_count_; }
  bool within_travel(const Vec3& theta_rad) const {
    return (theta_rad.array() >= travel_min_rad_).all() && (theta_rad.array() <= travel_max_rad_).all();
  }
  double arm_angle_at_index_rad() const { return angle_at_index_rad_; }

  // The workspace centre in the mechanism frame: the midpoint of the segment of
  // the symmetry axis (x = y = 0) on which the inverse kinematics has a
  // solution. Computed once by bisection on the two reach limits; for the
  // Novint geometry it is z = 0.1215 m, between the limits 0.0597 m and 0.1832 m.
  const Vec3& workspace_centre_m() const { return centre_; }
  double axis_reach_min_m() const { return axis_min_; }
  double axis_reach_max_m() const { return axis_max_; }

 private:
  FalconGeometry geometry_;
  std::array<double, 3> cos_arm_{};
  std::array<double, 3> sin_arm_{};
  double rad_per_count_ = 0.0;
  double angle_at_index_rad_ = 0.0;
  double travel_min_rad_ = 0.0;
  double travel_max_rad_ = 0.0;
  Vec3 centre_ = Vec3::Zero();
  double axis_min_ = 0.0;
  double axis_max_ = 0.0;
};

// Rows are the device axes written in mechanism coordinates:
// x_device = z_mech (toward the user), y_device = x_mech (right), z_device = y_mech (up).
inline Mat3 device_R_mechanism() {
  Mat3 R;
  R << 0, 0, 1,
       1, 0, 0,
       0, 1, 0;
  return R;
}

inline Vec3 mechanism_to_device(const FalconModel& model, const Vec3& mech_p) {
  return device_R_mechanism() * (mech_p - model.workspace_centre_m());
}

inline Vec3 device_to_mechanism(const FalconModel& model, const Vec3& device_p) {
  return device_R_mechanism().transpose() * device_p + model.workspace_centre_m();
}

// Free vectors (forces, velocities) only rotate.
inline Vec3 device_vector_to_mechanism(const Vec3& device_v) {
  return device_R_mechanism().transpose() * device_v;
}
inline Vec3 mechanism_vector_to_device(const Vec3& mech_v) { return device_R_mechanism() * mech_v; }

// Encoder count <-> arm angle, valid once the device has homed.
inline double encoder_to_angle_rad(const FalconModel& model, double counts) {
  return counts * model.rad_per_count() + model.arm_angle_at_index_rad();
}
inline double angle_to_encoder(const FalconModel& model, double angle_rad) {
  return (angle_rad - model.arm_angle_at_index_rad()) / model.rad_per_count();
}

}  // namespace falconry::devices
