// The ball-and-beam scene's settings: the struct whose initialisers are the
// defaults, and its parameter table (ball_beam_config.cpp), from which
// assets/scenes/ball_beam.toml is written.
#pragma once

#include <string>
#include <vector>

#include "core/param_table.hpp"

namespace falconry::scenes {

struct BallBeamConfig {
  // the ball (chosen: a 50 mm, 100 g ball, of the seed's game's order)
  double ball_radius_m = 0.025;
  double ball_mass_kg = 0.1;
  double ball_friction = 0.6;
  // Bullet's rolling friction is a length (resisting torque per newton of
  // contact force): a hard ball on wood rolls with a coefficient of about
  // 0.001 of its radius. More than that holds the ball still on a plate
  // tilted by a degree, which no real ball does.
  double rolling_friction = 2.5e-5;
  double restitution = 0.0;  // no bounce: a rolling ball stays on the plate
  // the plate and the room
  double plate_half_m = 0.2;  // a 40 cm square plate
  double plate_half_thickness_m = 0.01;
  double plate_height_m = 1.0;  // its centre above the floor: a table's height
  double plate_mass_kg = 0.3;   // a light (balsa-like) plate: quick on its coupling
  // the virtual coupling that turns the plate toward the hand's (scaled)
  // orientation, plate side: stiff enough that the plate follows the device
  // (the heaviest ball torque, m g times the half size, 0.2 N m, tilts it
  // 0.56 degrees from the hand's aim), damped near critically with the plate
  // and a ball (chosen, measured: 2 N m/rad let the ball's own weight tilt
  // the plate under a still hand, and it rolled off)
  double coupling_Nm_rad = 20.0;
  double coupling_Nm_s_rad = 1.0;
  double room_half_m = 2.5;
  double wall_height_m = 2.5;
  // how the device drives it
  double rotation_k = 1.0;
  double max_tilt_rad = 0.45;   // about 26 degrees
  double lever_m = 0.1;  // single Falcon: 10 cm of travel tilts it 1 rad
  // what the hand feels (gains in the panel; seeds here)
  double torque_gain = 1.0;
  double centring_Nm_rad = 0.0;
  double centring_Nm_s_rad = 0.0;
  int mode = 1;  // 0: Bullet's contact wrench, 1: eq. (21), the seed's
};

const std::vector<Param<BallBeamConfig>>& ball_beam_params();
// what no one bound can say; empty when sound
std::string check_ball_beam(const BallBeamConfig& config);

}  // namespace falconry::scenes
