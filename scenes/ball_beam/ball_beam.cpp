#include "scenes/ball_beam/ball_beam.hpp"

#include "scenes/ball_beam/ball_beam_player.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/low_pass.hpp"
#include "engine/teleoperation.hpp"

namespace falconry::scenes {

using engine::Colour;
using engine::Primitive;
using engine::Vec3f;
using Eigen::Quaterniond;

namespace {
constexpr double kG = 9.81;
constexpr double kOmegaCutoffHz = 30.0;   // the hand's angular velocity filter
constexpr double kTorqueCutoffHz = 40.0;  // the displayed torque's filter
constexpr double kFallBelow_m = 0.15;    // the ball this far under the plate centre has fallen
// the mouse's resolution: a pixel tilts the plate 0.1 degrees (the bound;
// a person balances a ball within a few degrees, so 30 px or more of play)
constexpr double kMouseTilt_rad_per_px = 0.1 * M_PI / 180.0;
// a new ball drops once the plate has been within this of level this long (chosen)
constexpr double kDropTilt_rad = 0.01;
// and it is drawn this far over the plate's centre, so it is seen waiting, not
// lying still on a tilted plate (chosen; the physics keeps it resting just over
// the plate, where a drop makes no new contact, and so no allocation, in the tick)
constexpr float kWaitDrawnAbove_m = 0.04f;
constexpr double kDropAfter_s = 0.3;

Quaterniond clamp_angle(const Quaterniond& q, double max_rad) {
  const Eigen::AngleAxisd aa(q);
  if (std::abs(aa.angle()) <= max_rad) return q;
  return Quaterniond(Eigen::AngleAxisd(std::copysign(max_rad, aa.angle()), aa.axis()));
}

Vec3 horizontal(Vec3 v) {
  v.z() = 0.0;
  return v;
}
}  // namespace

Quaterniond swing_of(const Quaterniond& q) {
  // q = swing * twist, the twist about z
  const double n = std::hypot(q.w(), q.z());
  if (n < 1e-12) return q;  // a half-turn swing: no twist to take out
  const Quaterniond twist(q.w() / n, 0.0, 0.0, q.z() / n);
  return (q * twist.conjugate()).normalized();
}

BallBeamScene::BallBeamScene(const BallBeamConfig& c) : TableScene(ball_beam_params(), c) {
  world_ = std::make_unique<engine::PhysicsWorld>(Vec3(0, 0, -kG));
  const engine::Material wood{0.6, 0.0, 0.1};
  world_->add_plane(Vec3::UnitZ(), 0.0, wood);  // the floor
  const double h = c.room_half_m, wh = 0.5 * c.wall_height_m;
  for (int side = 0; side < 4; ++side) {
    const double s = side % 2 ? 1.0 : -1.0;
    const Vec3 at = side < 2 ? Vec3(s * h, 0, wh) : Vec3(0, s * h, wh);
    const Vec3 half = side < 2 ? Vec3(0.05, h, wh) : Vec3(h, 0.05, wh);
    world_->add_box(half, 0.0, engine::BodyPose(at), engine::BodyKind::fixed, wood);
  }
  // the pedestal, under the plate with room for it to swing
  const double top = c.plate_height_m - c.plate_half_m * std::sin(c.max_tilt_rad) - 0.02;
  world_->add_box(Vec3(0.06, 0.06, 0.5 * top), 0.0, engine::BodyPose(Vec3(0, 0, 0.5 * top)),
                  engine::BodyKind::fixed, wood);
  plate_ = world_->add_box(Vec3(c.plate_half_m, c.plate_half_m, c.plate_half_thickness_m), c.plate_mass_kg,
                           engine::BodyPose(plate_centre()), engine::BodyKind::dynamic, wood);
  world_->add_pivot(plate_, plate_centre());
  const engine::Material ball{c.ball_friction, c.rolling_friction, c.restitution};
  ball_ = world_->add_sphere(c.ball_radius_m, c.ball_mass_kg, engine::BodyPose(plate_centre()),
                             engine::BodyKind::dynamic, ball);
  place_ball(Vec3::Zero());
}


BallBeamScene::~BallBeamScene() = default;

Vec3 BallBeamScene::plate_centre() const { return Vec3(0, 0, config_.plate_height_m); }

void BallBeamScene::new_ball(const Vec3& offset) {
  place_ball(offset);
  waiting_ = false;
  round_start_s_ = now_s_;
}

void BallBeamScene::place_ball(const Vec3& offset) {
  const Vec3 lift(0, 0, config_.plate_half_thickness_m + config_.ball_radius_m + 0.0005);
  world_->reset_body(ball_, engine::BodyPose(plate_centre() + plate_q_ * (offset + lift)));
}

void BallBeamScene::set_plate(const Quaterniond& tilt) {
  plate_q_ = target_q_ = tilt.normalized();
  target_omega_ = Vec3::Zero();
  world_->reset_body(plate_, engine::BodyPose(plate_centre(), plate_q_));
}

void BallBeamScene::step_world(double dt) {
  // the virtual coupling: toward the target orientation and its rate
  const Vec3 error = rotation_log((target_q_ * plate_q_.conjugate()).normalized());
  const Vec3 coupling = config_.coupling_Nm_rad * error +
                        config_.coupling_Nm_s_rad * (target_omega_ - world_->angular_velocity(plate_));
  world_->apply_torque(plate_, coupling);
  world_->step(dt);
  plate_q_ = world_->pose(plate_).orientation;
  // Contact impulses come and go between steps (the ball on a moving plate
  // touches, lifts by microns, touches): a first-order filter keeps that
  // chatter out of the hand. Linear per component: a zero stays zero.
  const Vec3 raw = config_.mode == 1 ? analytic_torque_Nm() : contact_torque_Nm();
  const double a = low_pass_factor(dt, kTorqueCutoffHz);
  tau_ball_ += a * (raw - tau_ball_);
}

Vec3 BallBeamScene::contact_torque_Nm() const {
  return world_->contact_wrench(plate_, ball_, plate_centre()).torque_Nm;
}

Vec3 BallBeamScene::analytic_torque_Nm() const {
  // eq. (21) in a z-up frame: p x (-m g z) = m g (-p_y, p_x, 0), while the ball is on the plate
  if (!world_->in_contact(plate_, ball_)) return Vec3::Zero();
  const Vec3 p = world_->pose(ball_).position_m - plate_centre();
  const double mg = config_.ball_mass_kg * kG;
  return Vec3(-p.y() * mg, p.x() * mg, 0.0);
}

Vec3 BallBeamScene::ball_on_plate_m() const {
  return plate_q_.conjugate() * (world_->pose(ball_).position_m - plate_centre());
}

Vec3 BallBeamScene::ball_velocity_m_s() const { return plate_q_.conjugate() * world_->linear_velocity(ball_); }

Quaterniond BallBeamScene::hand_for_tilt(const Quaterniond& tilt) const {
  return quaternion_power(tilt, 1.0 / config_.rotation_k) * home_;
}

Vec3 BallBeamScene::grip_for_tilt(const Quaterniond& tilt) const {
  const Vec3 r = rotation_log(tilt);
  return Vec3(r.y() * config_.lever_m, -r.x() * config_.lever_m, 0.0);
}

Wrench BallBeamScene::tick(const devices::DeviceSample& s, double t_s, double dt_s) {
  now_s_ = t_s;
  if (!started_) {
    last_hand_ = s.orientation;
    started_ = true;
  }
  // button 1 re-levels: the plate is level wherever the hand is now (its
  // orientation, or a single Falcon's grip)
  if ((s.buttons & 1) && !(last_buttons_ & 1)) {
    home_ = s.orientation;
    home_p_ = s.position_m;
  }
  last_buttons_ = s.buttons;

  const double k = config_.rotation_k, L = config_.lever_m;
  Vec3 hand_tilt = Vec3::Zero();  // the hand's tilt from home, as a rotation vector
  Vec3 omega = Vec3::Zero();      // and its rate
  if (dof_ >= 5) {
    const Quaterniond rel = (s.orientation * home_.conjugate()).normalized();
    target_q_ = clamp_angle(swing_of(quaternion_power(rel, k)), config_.max_tilt_rad);
    hand_tilt = rotation_log(swing_of(rel));
    const Vec3 raw = rotation_log((s.orientation * last_hand_.conjugate()).normalized()) / dt_s;
    const double a = low_pass_factor(dt_s, kOmegaCutoffHz);
    hand_omega_ += a * (raw - hand_omega_);
    omega = horizontal(hand_omega_);
    target_omega_ = k * omega;
    last_hand_ = s.orientation;
  } else {
    // a lever: +y (right) lowers the right edge, +x (toward you) the near edge
    const Vec3 p = s.position_m - home_p_;
    hand_tilt = Vec3(-p.y() / L, p.x() / L, 0.0);
    omega = Vec3(-s.velocity_m_s.y() / L, s.velocity_m_s.x() / L, 0.0);
    target_q_ = clamp_angle(rotation_exp(hand_tilt), config_.max_tilt_rad);
    target_omega_ = omega;
  }
  // a new ball waits over the centre until the plate has been level for a
  // moment: a round starts on a plate the player has in hand,
  // not in the middle of a swing (or of the device settling after homing)
  if (waiting_) {
    place_ball(Vec3::Zero());
    const bool calm = Eigen::AngleAxisd(plate_q_).angle() < kDropTilt_rad;
    level_since_s_ = calm ? std::min(level_since_s_, t_s) : t_s;
    if (t_s - level_since_s_ >= kDropAfter_s) {
      waiting_ = false;
      round_start_s_ = t_s;
    }
  }
  step_world(dt_s);

  // rounds: a ball under the plate has fallen; the next one waits over the centre
  const Vec3 ball = world_->pose(ball_).position_m;
  if (!waiting_ && ball.z() < config_.plate_height_m - kFallBelow_m) {
    ++rounds_;
    last_round_s_ = t_s - round_start_s_;
    best_s_ = std::max(best_s_, last_round_s_);
    waiting_ = true;
    level_since_s_ = t_s;
    place_ball(Vec3::Zero());
  }

  const Vec3 centring = -config_.centring_Nm_rad * hand_tilt - config_.centring_Nm_s_rad * omega;
  if (dof_ >= 5) return Wrench{Vec3::Zero(), k * config_.torque_gain * tau_ball_ + centring};
  // the lever's torque as a force at the grip: F . v = tau . omega
  const Vec3 tau = config_.torque_gain * tau_ball_ + centring;
  return Wrench{Vec3(tau.y() / L, -tau.x() / L, 0.0), Vec3::Zero()};
}

void BallBeamScene::annotate(engine::HapticSnapshot& s) const {
  annotate_params(s);
  BallBeamView v;
  v.falls = rounds_;
  v.waiting = waiting_;
  v.balance_s = waiting_ ? 0.0 : now_s_ - round_start_s_;
  v.best_s = best_s_;
  v.last_round_s = last_round_s_;
  const engine::BodyPose b = world_->pose(ball_);
  const Vec3 on = plate_q_.conjugate() * (b.position_m - plate_centre());
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    v.tau_ball_Nm[k] = tau_ball_[i];
    v.ball_on_plate_m[k] = on[i];
    v.ball_m[k] = b.position_m[i];
  }
  v.plate = body_pose(plate_centre(), plate_q_);
  v.ball = body_pose(b.position_m, b.orientation);
  engine::write_view(s, v);
}

void BallBeamScene::draw(const engine::HapticSnapshot& s, engine::DrawList& d) const {
  using engine::pose_matrix;
  const auto& c = config_;
  const float h = static_cast<float>(c.room_half_m), wall = static_cast<float>(c.wall_height_m);
  const Eigen::Quaternionf none = Eigen::Quaternionf::Identity();
  const Vec3f centre = plate_centre().cast<float>();
  d.bounds_centre = Vec3f(0, 0, 0.6f);
  d.bounds_radius_m = 1.1f;
  d.light_direction = Vec3f(0.3f, 0.45f, 1.0f).normalized();
  d.add(Primitive::kPlane, pose_matrix(Vec3f::Zero(), none, Vec3f(2 * h, 2 * h, 1)), Colour(0.55f, 0.5f, 0.45f, 1));
  for (int side = 0; side < 4; ++side) {
    const float sgn = side % 2 ? 1.0f : -1.0f;
    const Vec3f at = side < 2 ? Vec3f(sgn * h, 0, 0.5f * wall) : Vec3f(0, sgn * h, 0.5f * wall);
    const Vec3f size = side < 2 ? Vec3f(0.1f, 2 * h, wall) : Vec3f(2 * h, 0.1f, wall);
    d.add(Primitive::kBox, pose_matrix(at, none, size), Colour(0.78f, 0.74f, 0.66f, 1), false);
  }
  const float top = static_cast<float>(c.plate_height_m - c.plate_half_m * std::sin(c.max_tilt_rad) - 0.02);
  d.add(Primitive::kBox, pose_matrix(Vec3f(0, 0, 0.5f * top), none, Vec3f(0.12f, 0.12f, top)),
        Colour(0.3f, 0.3f, 0.33f, 1));
  const float ph = static_cast<float>(c.plate_half_m), pt = static_cast<float>(c.plate_half_thickness_m);
  const BallBeamView v = engine::read_view<BallBeamView>(s);
  d.add(Primitive::kBox, body_matrix(v.plate, Vec3f(2 * ph, 2 * ph, 2 * pt)), Colour(0.85f, 0.65f, 0.35f, 1));
  engine::SnapshotBody ball = v.ball;
  if (v.waiting) ball.position[2] += kWaitDrawnAbove_m;  // waiting, over the plate
  d.add(Primitive::kSphere, body_matrix(ball, Vec3f::Constant(static_cast<float>(c.ball_radius_m))),
        Colour(0.85f, 0.12f, 0.1f, v.waiting ? 0.6f : 1.0f));
  const Vec3f tau(static_cast<float>(v.tau_ball_Nm[0]), static_cast<float>(v.tau_ball_Nm[1]),
                  static_cast<float>(v.tau_ball_Nm[2]));
  d.torque_arrow(centre + Vec3f(0, 0, 0.05f), tau, 0.15f, 0.1f, Colour(0.2f, 0.8f, 0.35f, 1));
}

MouseMapping BallBeamScene::mouse(const ParamValues& live) const {
  MouseMapping m;
  m.rad_per_px = kMouseTilt_rad_per_px / live_value(live, "device.rotation_k");
  m.metres_per_px = kMouseTilt_rad_per_px * config_.lever_m;
  m.drag_tilts = true;
  return m;
}

void BallBeamScene::home_camera(engine::OrbitCamera& c) const {
  c.home(plate_centre().cast<float>(), 1.3f, 0.5f, 0.55f);  // from the operator's side, a little to the right
}

std::string BallBeamScene::overlay(const engine::HapticSnapshot& s) const {
  const BallBeamView v = engine::read_view<BallBeamView>(s);
  char line[256];
  // the best round only once a round has ended
  char best[48] = "";
  if (v.falls > 0) std::snprintf(best, sizeof best, "   best %.1f s", v.best_s);
  if (v.waiting)
    std::snprintf(line, sizeof line,
                  "the next ball drops when the plate is level: tilt it back, or press 1 (Space) to re-level "
                  "where the hand is%s   falls %d",
                  best, v.falls);
  else
    std::snprintf(line, sizeof line, "balance %.1f s%s   falls %d", v.balance_s, best, v.falls);
  return line;
}

SceneKind ball_beam_kind() {
  SceneKind k;
  k.name = BallBeamScene::kName;
  k.title = BallBeamScene::kTitle;
  k.summary = "seed 001's game: keep a ball on a tilting plate, feeling its torque";
  k.file = "scenes/ball_beam.toml";
  k.defaults = [] {
    return std::make_unique<TypedSettings<BallBeamConfig, BallBeamScene>>(ball_beam_params(), check_ball_beam);
  };
  k.player = [](Scene& scene) { return ball_beam_player(static_cast<BallBeamScene&>(scene)); };
  using V = BallBeamView;
  k.view_fields = {view_column("falls", &V::falls), view_column("balance_s", &V::balance_s),
                   view_column("best_s", &V::best_s), view_column("last_round_s", &V::last_round_s)};
  add_view_columns(k.view_fields, "tau_ball_", "_Nm", &V::tau_ball_Nm);
  add_view_columns(k.view_fields, "ball_on_plate_", "_m", &V::ball_on_plate_m);
  add_view_columns(k.view_fields, "ball_", "_m", &V::ball_m);
  return k;
}

}  // namespace falconry::scenes
