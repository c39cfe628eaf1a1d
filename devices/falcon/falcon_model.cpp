#include "devices/falcon/falcon_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "devices/falcon/falcon_kinematics.hpp"

namespace falconry::devices {

namespace {

bool reachable_on_axis(const FalconModel& model, double z) {
  FalconIk ik;
  return inverse_kinematics(model, Vec3(0.0, 0.0, z), ik) == IkStatus::ok;
}

// Bisection between a reachable and an unreachable point on the axis.
double reach_limit(const FalconModel& model, double inside, double outside) {
  for (int i = 0; i < 80 && std::abs(outside - inside) > 1e-10; ++i) {
    const double mid = 0.5 * (inside + outside);
    (reachable_on_axis(model, mid) ? inside : outside) = mid;
  }
  return inside;
}

}  // namespace

FalconModel::FalconModel(const FalconGeometry& geometry) : geometry_(geometry) {
  constexpr double deg = std::numbers::pi / 180.0;
  for (int i = 0; i < 3; ++i) {
    cos_arm_[i] = std::cos(geometry_.arm_angle_deg[i] * deg);
    sin_arm_[i] = std::sin(geometry_.arm_angle_deg[i] * deg);
  }
  // one count turns the motor by 2 pi / counts; the capstan turns the arm drum
  // by the ratio of the diameters
  rad_per_count_ = 2.0 * std::numbers::pi / geometry_.counts_per_motor_rev *
                   (geometry_.capstan_diameter_m / geometry_.drum_diameter_m);
  angle_at_index_rad_ = geometry_.arm_angle_at_index_deg * deg;
  travel_min_rad_ = geometry_.arm_travel_min_deg * deg;
  travel_max_rad_ = geometry_.arm_travel_max_deg * deg;

  // find one reachable point on the symmetry axis, then both reach limits
  const double depth = 4.0 * (geometry_.a + geometry_.b);
  const int samples = 400;
  double inside = std::nan("");
  for (int i = 1; i < samples && std::isnan(inside); ++i) {
    const double z = depth * i / samples;
    if (reachable_on_axis(*this, z)) inside = z;
  }
  if (std::isnan(inside)) throw std::invalid_argument("Falcon geometry has no reachable point on its axis");
  // walk outward to the far limit from the first reachable sample
  double outside = inside;
  while (outside < depth && reachable_on_axis(*this, outside)) outside += depth / samples;
  axis_min_ = reach_limit(*this, inside, inside - depth / samples);
  axis_max_ = reach_limit(*this, outside - depth / samples, outside);
  centre_ = Vec3(0.0, 0.0, 0.5 * (axis_min_ + axis_max_));
}

}  // namespace falconry::devices
