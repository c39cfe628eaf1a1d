// The ball-and-beam virtual environment of seed 001 (section 4.1): a room with
// four walls, a pedestal in its middle carrying a swinging plate, a ball that
// rolls on the plate under gravity (Bullet). The operator tilts the plate with
// the device and keeps the ball from falling; the device displays the torque
// the ball exerts on the plate.
//
// World frame: the device frame's axes (x toward the operator, y right, z up),
// origin on the floor at the room's centre.
//
// How the plate is driven: as a dynamic body on a ball joint at its centre,
// turned toward the hand's (scaled, tilt-only) orientation by a stiff virtual
// coupling, a rotational spring and damper (CHAI3D's and Colgate's virtual
// coupling). A kinematic plate that follows the hand exactly was tried first:
// with seed 000's k = 2 and the contact torque displayed, it reflected the
// ball's whole inertia into the hand with a tick of delay, and the emulated
// wrist went into a limit cycle that bounced the ball off the plate. On the
// coupling the ball's dynamics stay in Bullet, integrated with the plate's.
// The coupling is stiff enough that the plate follows the device (seed 001):
// a soft one (2 N m/rad) let the ball's own weight tilt the plate under a
// still hand, and the ball rolled off.
//
// The plate is level when the device is at its own level (identity in the
// device frame); button 1 makes it level wherever the hand is. Each ball
// waits over the centre until the plate has been level for a moment, then
// drops: a still hand keeps it there.
//
// Displayed torque, at the tool (device frame):
//   k s tau_ball + tau_centring
// where tau_ball is the torque of the ball on the plate about its centre,
// either eq. (21) (mode 1, the default and seed 001's: p x (-m g z) while the
// ball is on the plate) or Bullet's contacts (mode 0), k the rotation scaling
// (by virtual work: the plate turns k times the hand, so the hand feels k
// times the torque), s a display gain, and tau_centring a spring and damper
// toward the level plate (horizontal, like tau_ball, so wrist joint 4, whose
// axis is vertical, gets no torque at all in mode 1). Seed 001's defaults:
// k = 1 (the plate follows the device), s = 1, no centring: the hand feels
// tau_v itself.
// A single Falcon tilts the plate with its position (a lever of length L:
// tilt = displacement / L) and feels the same torque as a force, F = tau / L.
//
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "engine/physics_world.hpp"
#include "engine/workspace_scaling.hpp"
#include "scenes/ball_beam/ball_beam_config.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_kind.hpp"

namespace falconry::scenes {

// what a frame and the record need of the game
struct BallBeamView {
  std::int32_t falls = 0;  // rounds ended
  bool waiting = true;     // a new ball waits for a level plate
  double balance_s = 0.0;  // this round's time so far
  double best_s = 0.0;     // the longest round that ended
  double last_round_s = 0.0;
  std::array<double, 3> tau_ball_Nm{};      // the ball's torque on the plate, world
  std::array<double, 3> ball_on_plate_m{};  // the ball from the plate's centre, in the plate's axes
  std::array<double, 3> ball_m{};           // the ball, world
  engine::SnapshotBody plate, ball;
};

class BallBeamScene final : public TableScene<BallBeamConfig> {
 public:
  explicit BallBeamScene(const BallBeamConfig& config = {});
  ~BallBeamScene() override;
  static constexpr const char* kName = "ball-beam";  // on the command line
  static constexpr const char* kTitle = "ball and beam";
  std::string name() const override { return kName; }
  std::string title() const override { return kTitle; }
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  void annotate(engine::HapticSnapshot& snapshot) const override;
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override;
  void home_camera(engine::OrbitCamera& camera) const override;
  std::string overlay(const engine::HapticSnapshot& snapshot) const override;
  void attach(int degrees_of_freedom) override { dof_ = degrees_of_freedom; }
  // a pixel of left-drag tilts the plate 0.1 degrees, through k or the lever
  MouseMapping mouse(const ParamValues& live) const override;

  // --- haptic thread (and the scripted operator, which runs there) ---
  // the ball relative to the plate centre, in the level plate's axes
  Vec3 ball_on_plate_m() const;
  Vec3 ball_velocity_m_s() const;
  // the plate's tilt now, and the hand orientation that gives a wanted tilt
  const Eigen::Quaterniond& plate_orientation() const { return plate_q_; }
  Eigen::Quaterniond hand_for_tilt(const Eigen::Quaterniond& tilt) const;
  // a single Falcon's grip position for a wanted tilt (the lever, inverted)
  Vec3 grip_for_tilt(const Eigen::Quaterniond& tilt) const;
  int degrees_of_freedom() const { return dof_; }
  // places a new ball (at rest) on the plate and starts its round; tests set the plate directly
  void new_ball(const Vec3& offset_on_plate_m = Vec3::Zero());
  // tests: puts the plate at `tilt`, at rest, and holds it there on its coupling
  void set_plate(const Eigen::Quaterniond& tilt);
  // one physics step, the coupling pulling toward the held tilt
  void step_world(double dt_s);
  Vec3 contact_torque_Nm() const;
  Vec3 analytic_torque_Nm() const;
  int rounds() const { return rounds_; }
  // a new ball waiting for a level plate; the time since this round's ball dropped
  bool ball_waiting() const { return waiting_; }
  double round_s() const { return waiting_ ? 0.0 : now_s_ - round_start_s_; }

 private:
  Vec3 plate_centre() const;
  void place_ball(const Vec3& offset_on_plate_m);

  std::unique_ptr<engine::PhysicsWorld> world_;
  int plate_ = -1, ball_ = -1;
  // haptic thread state
  bool started_ = false;
  // the hand's orientation that levels the plate: the device's own level
  // until button 1 makes it wherever the hand is
  Eigen::Quaterniond home_ = Eigen::Quaterniond::Identity();
  Vec3 home_p_ = Vec3::Zero();  // a single Falcon's level grip
  bool waiting_ = true;  // the ball waits over the centre for a level plate
  double level_since_s_ = 0.0;
  Eigen::Quaterniond plate_q_ = Eigen::Quaterniond::Identity();    // as Bullet has it
  Eigen::Quaterniond target_q_ = Eigen::Quaterniond::Identity();   // where the coupling pulls it
  Vec3 target_omega_ = Vec3::Zero();
  Eigen::Quaterniond last_hand_ = Eigen::Quaterniond::Identity();
  Vec3 hand_omega_ = Vec3::Zero();  // filtered angular velocity of the hand, world
  std::uint8_t last_buttons_ = 0;
  Vec3 tau_ball_ = Vec3::Zero();
  double round_start_s_ = 0.0, now_s_ = 0.0, best_s_ = 0.0, last_round_s_ = 0.0;
  int rounds_ = 0;
  int dof_ = 6;
};

// tilt only: the rotation without its twist about the vertical
Eigen::Quaterniond swing_of(const Eigen::Quaterniond& q);

SceneKind ball_beam_kind();

}  // namespace falconry::scenes
