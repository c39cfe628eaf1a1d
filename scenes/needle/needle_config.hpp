// The needle-insertion scene's settings: the phantom, the slave arm, the
// teleoperation's gains, the force sensor. The struct's initialisers are the
// defaults; its parameter table (needle_config.cpp) is what
// assets/scenes/needle.toml is written from.
#pragma once

#include <vector>

#include "engine/teleoperation.hpp"
#include "core/param_table.hpp"
#include "scenes/needle/slave_arm.hpp"
#include "scenes/needle/tissue.hpp"

namespace falconry::scenes {

enum class TeleoperationScheme { kUncoupled = 0, kCoupled = 1 };

struct NeedleConfig {
  NeedleConfig() {
    // the phantom on the table in front of the arm: 42 mm tall (2 mm skin
    // over 40 mm wax), its top 30 cm out along the arm's x
    tissue.surface_z_m = 0.042;
    tissue.centre_m = Vec2(0.30, 0.0);
  }
  TissueConfig tissue = skin_over_wax();
  SlaveArmGeometry arm{};
  // where the needle's tip is with the master at its home: above the middle
  // of the phantom (chosen: 10 mm clear of the skin)
  double home_above_m = 0.010;

  // teleoperation (the panel's seeds)
  TeleoperationScheme scheme = TeleoperationScheme::kUncoupled;
  double translation_scale = 1.0;  // chosen: the Falcon's few centimetres are the insertion's
  double rotation_k = 2.0;         // seed 000's constant law
  double force_gain = 1.0;         // displayed / slave-side force (chosen)
  double torque_gain = 1.0;        // displayed / slave-side torque (chosen)
  engine::AdmittanceParams admittance{};                                   // Table 1 (and the chosen mass)
  engine::CouplingGains coupling = engine::coupling_preset_coupled();      // Table 1
  double switch_s = 0.5;  // a scheme switch blends the coupling in or out over this long

  // the force/torque sensor at the tip (chosen: of a small six-axis sensor's
  // order, e.g. 1/100 N and 1/5000 N m of noise), and its low-pass filter
  double sensor_noise_N = 0.01;
  double sensor_noise_Nm = 2.0e-4;
  double sensor_cutoff_Hz = 50.0;

  // the arm's joint servo: a first-order lag and a speed limit (chosen)
  double servo_time_constant_s = 0.005;
  double joint_speed_rad_s = 2.0;
  // after a fault the arm takes up the master again once the commanded pose
  // comes back this close to where it holds
  double reengage_m = 0.005;
  double reengage_rad = 0.1;
};

const std::vector<Param<NeedleConfig>>& needle_params();

}  // namespace falconry::scenes
