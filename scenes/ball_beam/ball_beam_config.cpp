#include "scenes/ball_beam/ball_beam_config.hpp"

#include <cmath>

namespace falconry::scenes {

const std::vector<Param<BallBeamConfig>>& ball_beam_params() {
  using P = Param<BallBeamConfig>;
  constexpr Origin chosen = Origin::chosen, seed = Origin::seed;
  constexpr Use setup = Use::setup;
  static const std::vector<P> table = {
      // what the hand feels: the panel's
      {{"feel.torque_gain", "torque display gain", "", 0.0, 6.0, seed,
        "seed 001 displays the virtual torque itself: the ball's torque, times k, times this (1), is displayed; up to "
        "6, where the scripted game's torque is cut at the device's limit most of the time (demo torque-display)"},
       FALCONRY_FIELD(BallBeamConfig, torque_gain)},
      {{"feel.centring_Nm_rad", "centring spring", "N m/rad", 0.0, 0.3, chosen,
        "a spring toward the level plate: off, as in seed 001 (a still hand keeps the ball without it)"},
       FALCONRY_FIELD(BallBeamConfig, centring_Nm_rad)},
      {{"feel.centring_Nm_s_rad", "centring damper", "N m s/rad", 0.0, 0.02, chosen,
        "the centring spring's damper: off, as the spring"},
       FALCONRY_FIELD(BallBeamConfig, centring_Nm_s_rad)},
      {{"device.rotation_k", "rotation scaling k", "", 0.5, 4.0, seed,
        "seed 001: the plate follows the device (1); seed 000's quaternion scaling turns it k times the hand"},
       FALCONRY_FIELD(BallBeamConfig, rotation_k)},
      {{"feel.mode", "displayed torque", "", 0.0, 1.0, chosen,
        "analytic, seed 001's eq. (21) while the ball is on the plate; contact, Bullet's contact wrench, also "
        "carries the ball's bounces and inertia (measured: on the stiff plate its chatter reached the wrist's hand)",
        Use::live, {"contact", "analytic"}},
       FALCONRY_FIELD(BallBeamConfig, mode)},
      // the ball
      {{"ball.radius_m", "ball radius", "m", 0.005, 0.1, chosen, "a 50 mm ball, of the seed's game's order", setup},
       FALCONRY_FIELD(BallBeamConfig, ball_radius_m)},
      {{"ball.mass_kg", "ball mass", "kg", 0.001, 2.0, chosen, "a 100 g ball", setup},
       FALCONRY_FIELD(BallBeamConfig, ball_mass_kg)},
      {{"ball.friction", "ball friction", "", 0.0, 2.0, chosen, "wood on wood", setup},
       FALCONRY_FIELD(BallBeamConfig, ball_friction)},
      {{"ball.rolling_friction", "ball rolling friction", "m", 0.0, 0.01, chosen,
        "Bullet's is a length (resisting torque per newton): about 0.001 of the radius, a hard ball on wood; more "
        "holds the ball still on a plate tilted by a degree, which no real ball does",
        setup},
       FALCONRY_FIELD(BallBeamConfig, rolling_friction)},
      {{"ball.restitution", "ball restitution", "", 0.0, 1.0, chosen, "no bounce: a rolling ball stays on the plate",
        setup},
       FALCONRY_FIELD(BallBeamConfig, restitution)},
      // the plate
      {{"plate.half_size_m", "plate half size", "m", 0.05, 1.0, chosen, "a 40 cm square plate", setup},
       FALCONRY_FIELD(BallBeamConfig, plate_half_m)},
      {{"plate.half_thickness_m", "plate half thickness", "m", 0.002, 0.05, chosen, "a 2 cm plate", setup},
       FALCONRY_FIELD(BallBeamConfig, plate_half_thickness_m)},
      {{"plate.height_m", "plate height", "m", 0.3, 2.0, chosen, "its centre above the floor: a table's height",
        setup},
       FALCONRY_FIELD(BallBeamConfig, plate_height_m)},
      {{"plate.max_tilt_rad", "largest tilt", "rad", 0.05, 1.2, chosen, "about 26 degrees either way", setup},
       FALCONRY_FIELD(BallBeamConfig, max_tilt_rad)},
      {{"plate.mass_kg", "plate mass", "kg", 0.01, 20.0, chosen, "a light (balsa-like) plate, quick on its coupling",
        setup},
       FALCONRY_FIELD(BallBeamConfig, plate_mass_kg)},
      // the virtual coupling that turns the plate toward the hand, plate side
      {{"coupling.stiffness_Nm_rad", "plate coupling stiffness", "N m/rad", 0.01, 100.0, chosen,
        "the plate follows the device: the heaviest ball torque (0.2 N m) tilts it 0.56 degrees off the hand's aim",
        setup},
       FALCONRY_FIELD(BallBeamConfig, coupling_Nm_rad)},
      {{"coupling.damping_Nm_s_rad", "plate coupling damping", "N m s/rad", 0.0, 10.0, chosen,
        "near critical damping with the plate and a ball", setup},
       FALCONRY_FIELD(BallBeamConfig, coupling_Nm_s_rad)},
      // the room
      {{"room.half_size_m", "room half size", "m", 1.0, 20.0, chosen, "a 5 m square room with four walls (the seed's)",
        setup},
       FALCONRY_FIELD(BallBeamConfig, room_half_m)},
      {{"room.wall_height_m", "room wall height", "m", 0.5, 10.0, chosen, "", setup},
       FALCONRY_FIELD(BallBeamConfig, wall_height_m)},
      // the device
      {{"device.lever_m", "single Falcon's lever", "m", 0.01, 0.5, chosen,
        "a single Falcon tilts the plate 1 rad per 10 cm of travel: its workspace spans the plate's tilt (5 cm was "
        "twice as touchy, and through a relaxed grip the ball's torque tipped the plate faster than a player "
        "could catch it)", setup},
       FALCONRY_FIELD(BallBeamConfig, lever_m)},
  };
  return table;
}

std::string check_ball_beam(const BallBeamConfig& c) {
  if (c.plate_height_m - c.plate_half_m * std::sin(c.max_tilt_rad) < 0.1)
    return "the plate is too low to tilt that far without touching the floor (plate.height_m, plate.half_size_m, "
           "plate.max_tilt_rad)";
  return {};
}

}  // namespace falconry::scenes
