// Workspace scaling of seed 000, section 4: translation by a factor, rotation
// by a quaternion power about a home orientation,
//   q_s = (q q0^-1)^k q0,
// with constant k, or k growing with the angle from q0 (the non-linear law of
// Poupyrev et al., "Non-isomorphic 3D rotational techniques", CHI 2000).
// Both can be re-homed (a clutch) without a jump in the output: re-homing
// makes the current output the new reference.
#pragma once

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"
#include "core/rotation.hpp"

namespace falconry::engine {

struct RotationScalingParams {
  enum class Law { constant, nonlinear };
  Law law = Law::constant;
  double k = 2.0;  // constant law (seed 000: 2)
  // non-linear law: k = 1 up to threshold, then 1 + gain (angle - threshold)^2, at most k_max.
  // Chosen values: isomorphic for small motions, doubling the angle by ~20 degrees.
  double threshold_rad = 0.087;  // 5 degrees
  double gain_per_rad2 = 30.0;
  double k_max = 3.0;
};

class RotationScaling {
 public:
  explicit RotationScaling(RotationScalingParams params = {},
                           const Eigen::Quaterniond& home = Eigen::Quaterniond::Identity());

  // the amplification for a relative rotation of this angle
  double gain(double angle_rad) const;
  Eigen::Quaterniond scale(const Eigen::Quaterniond& q) const;
  // clutch: q becomes the home, the output it had becomes the reference
  void rehome(const Eigen::Quaterniond& q);

  const Eigen::Quaterniond& home() const { return home_; }

 private:
  RotationScalingParams params_;
  Eigen::Quaterniond home_;
  Eigen::Quaterniond reference_;  // output at the home (q0 itself until the first clutch)
};

class TranslationScaling {
 public:
  explicit TranslationScaling(double factor = 1.0, const Vec3& home = Vec3::Zero())
      : factor_(factor), home_(home), reference_(home) {}
  Vec3 scale(const Vec3& p) const { return reference_ + factor_ * (p - home_); }
  void rehome(const Vec3& p) {
    reference_ = scale(p);
    home_ = p;
  }
  double factor() const { return factor_; }

 private:
  double factor_;
  Vec3 home_;
  Vec3 reference_;
};

}  // namespace falconry::engine
