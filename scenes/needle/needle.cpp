#include "scenes/needle/needle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/low_pass.hpp"
#include "engine/workspace_scaling.hpp"

namespace falconry::scenes {

using engine::Colour;
using engine::pose_matrix;
using engine::Primitive;
using engine::Vec3f;
using Eigen::Quaterniond;

namespace {

enum Param : std::size_t {
  kScheme,
  kTranslationScale,
  kRotationK,
  kForceGain,
  kTorqueGain,
  kStiffness,
  kDamping,
  kStiffnessMoment,
  kDampingMoment,
  kCouplingStiffness,
  kCouplingDamping,
  kCouplingStiffnessMoment,
  kCouplingDampingMoment,
  kMass,
  kSensorCutoff,
  kSensorNoise,
};

constexpr double kRateCutoffHz = 30.0;  // the master's velocity and angular velocity filter
constexpr int kGrid = 97;                // the skin's surface, vertices per side

// a rod from a to b
void link(engine::DrawList& d, const Vec3& a, const Vec3& b, float radius, const Colour& colour) {
  d.rod(a.cast<float>(), b.cast<float>(), radius, colour);
}

Vec3f to_f(const float p[3]) { return Vec3f(p[0], p[1], p[2]); }

}  // namespace

NeedleScene::NeedleScene(const NeedleConfig& c)
    : config_(c), phantom_(c.tissue), admittance_(c.admittance), scheme_(c.scheme),
      tool_home_(Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitY())) {
  const auto& a = c.admittance;
  const auto& k = c.coupling;
  params_ = {
      {"scheme", "scheme: 0 uncoupled (Fig. 6), 1 coupled (Fig. 7)", static_cast<double>(c.scheme), 0.0, 1.0},
      {"translation_scale", "translation scaling", c.translation_scale, 0.2, 4.0},
      {"rotation_k", "rotation scaling k", c.rotation_k, 0.5, 4.0},
      {"force_gain", "force display gain", c.force_gain, 0.0, 3.0},
      {"torque_gain", "torque display gain", c.torque_gain, 0.0, 3.0},
      {"admittance_K_N_m", "controller stiffness K [N/m]", a.stiffness.force, 10.0, 1000.0},
      {"admittance_B_N_s_m", "controller damping B [N s/m]", a.damping.force, 1.0, 200.0},
      {"admittance_K_Nm_rad", "controller stiffness K [N m/rad]", a.stiffness.moment, 0.2, 50.0},
      {"admittance_B_Nm_s_rad", "controller damping B [N m s/rad]", a.damping.moment, 0.05, 10.0},
      {"coupling_K_N_m", "coupling stiffness Kc [N/m]", k.stiffness.force, 0.0, 1000.0},
      {"coupling_B_N_s_m", "coupling damping Bc [N s/m]", k.damping.force, 0.0, 50.0},
      {"coupling_K_Nm_rad", "coupling stiffness Kc [N m/rad]", k.stiffness.moment, 0.0, 20.0},
      {"coupling_B_Nm_s_rad", "coupling damping Bc [N m s/rad]", k.damping.moment, 0.0, 5.0},
      {"admittance_M_kg", "controller mass M [kg] (chosen)", a.mass.force, 0.1, 10.0},
      {"sensor_cutoff_Hz", "F/T sensor filter [Hz]", c.sensor_cutoff_Hz, 5.0, 400.0},
      {"sensor_noise_N", "F/T sensor noise [N]", c.sensor_noise_N, 0.0, 0.2},
  };
  blend_ = scheme_ == TeleoperationScheme::kCoupled ? 1.0 : 0.0;
  if (const auto q = joints_for(needle_home_m())) q_ = *q;
  else fault_ = true;  // the configuration's checks keep this from happening
  q_cmd_ = q_;
  tool_ = slave_forward(config_.arm, q_);
  x_m_ = tool_;
  admittance_.reset(tool_.position_m, tool_.orientation);
  skin_grid_ = engine::flat_grid(kGrid, kGrid, static_cast<float>(2.0 * c.tissue.half_size_m),
                                 static_cast<float>(2.0 * c.tissue.half_size_m));
  skin_mesh_ = engine::grid_mesh(skin_grid_);
}

Vec3 NeedleScene::needle_home_m() const {
  const TissueConfig& t = config_.tissue;
  return Vec3(t.centre_m.x(), t.centre_m.y(), t.surface_z_m + config_.home_above_m);
}

std::optional<Joints6> NeedleScene::joints_for(const Vec3& tip) const {
  // from an elbow-up guess over the phantom, so the nearest solution is that one
  const Joints6 guess{0.0, 1.2, -2.0, 0.0, 0.8, 0.0};
  return slave_inverse(config_.arm, ArmPose(tip, tool_home_), guess);
}

void NeedleScene::apply(const ParamValues& v) {
  scheme_ = v[kScheme] >= 0.5 ? TeleoperationScheme::kCoupled : TeleoperationScheme::kUncoupled;
  config_.translation_scale = std::max(0.05, v[kTranslationScale]);
  config_.rotation_k = std::max(0.1, v[kRotationK]);
  config_.force_gain = v[kForceGain];
  config_.torque_gain = v[kTorqueGain];
  engine::AdmittanceParams a;
  a.stiffness = {std::max(1.0, v[kStiffness]), std::max(0.01, v[kStiffnessMoment])};
  a.damping = {std::max(0.0, v[kDamping]), std::max(0.0, v[kDampingMoment])};
  a.mass = {std::max(0.01, v[kMass]), config_.admittance.mass.moment};
  config_.admittance = a;
  admittance_.set_params(a);
  config_.coupling.stiffness = {std::max(0.0, v[kCouplingStiffness]), std::max(0.0, v[kCouplingStiffnessMoment])};
  config_.coupling.damping = {std::max(0.0, v[kCouplingDamping]), std::max(0.0, v[kCouplingDampingMoment])};
  config_.sensor_cutoff_Hz = std::max(1.0, v[kSensorCutoff]);
  config_.sensor_noise_N = std::max(0.0, v[kSensorNoise]);
}

void NeedleScene::home(const devices::DeviceSample& s, bool clutch) {
  // Position: relative, from wherever the hand is when the scene starts (an
  // absolute map would drive a needle held low straight into the phantom).
  // Orientation: absolute at the start, as the devices report it (identity
  // with the stylus or the wrist upright: the needle points down), so the
  // needle is as upright as the stylus; a clutch makes both relative.
  master_home_p_ = s.position_m;
  master_home_q_ = clutch ? s.orientation : Quaterniond::Identity();
  anchor_ = tool_;
  if (!clutch) anchor_.orientation = tool_home_;
  last_q_m_ = tool_.orientation;
  homed_ = true;
}

Vec3 NeedleScene::hand_for_target(const Vec3& x_m) const {
  return master_home_p_ + (x_m - anchor_.position_m) / config_.translation_scale;
}

void NeedleScene::publish_holes() {
  const auto& holes = phantom_.holes();
  const std::size_t shown = hole_count_.load(std::memory_order_relaxed);
  const std::size_t n = std::min(holes.size(), kDrawnHoles);
  if (n == shown) return;
  for (std::size_t i = shown; i < n; ++i) {
    hole_xy_[2 * i].store(static_cast<float>(holes[i].at_m.x()), std::memory_order_relaxed);
    hole_xy_[2 * i + 1].store(static_cast<float>(holes[i].at_m.y()), std::memory_order_relaxed);
  }
  hole_count_.store(n, std::memory_order_release);
}

Wrench NeedleScene::tick(const devices::DeviceSample& s, double, double dt) {
  if (!homed_) home(s, false);
  // button 1: the clutch. The master's pose now commands the pose the arm holds.
  const bool clutch = (s.buttons & 1) && !(last_buttons_ & 1);
  last_buttons_ = s.buttons;
  if (clutch) {
    home(s, true);
    admittance_.reset(tool_.position_m, tool_.orientation);
    fault_ = false;
  }

  // the master, scaled into the slave's space: seed 000 section 4
  x_m_.position_m = anchor_.position_m + config_.translation_scale * (s.position_m - master_home_p_);
  x_m_.orientation = dof_ >= 5 ? (quaternion_power((s.orientation * master_home_q_.conjugate()).normalized(),
                                                           config_.rotation_k) *
                                  anchor_.orientation)
                                     .normalized()
                               : anchor_.orientation;
  // the master's rates for the coupling's damper, low-passed: B_c times the
  // encoders' velocity noise was a 0.05 N buzz in the hand
  const double a_rate = low_pass_factor(dt, kRateCutoffHz);
  v_m_ += a_rate * (config_.translation_scale * s.velocity_m_s - v_m_);
  const Vec3 w_raw = rotation_log((x_m_.orientation * last_q_m_.conjugate()).normalized()) / dt;
  w_m_ += a_rate * (w_raw - w_m_);
  last_q_m_ = x_m_.orientation;

  // the scheme: the coupling's share moves toward it over switch_s
  const double want = scheme_ == TeleoperationScheme::kCoupled ? 1.0 : 0.0;
  const double rate = config_.switch_s > 0.0 ? dt / config_.switch_s : 1.0;
  blend_ = std::clamp(want, blend_ - rate, blend_ + rate);

  // the coupling between the master and the slave's measured tip (Fig. 7)
  coupling_ = engine::coupling(config_.coupling, x_m_.position_m, v_m_, tool_.position_m, v_tool_, x_m_.orientation,
                               w_m_, tool_.orientation, w_tool_);

  if (fault_) {
    // holding: the arm waits for the master to come back to it
    const bool near = (x_m_.position_m - tool_.position_m).norm() <= config_.reengage_m &&
                      x_m_.orientation.angularDistance(tool_.orientation) <= config_.reengage_rad;
    if (near && slave_inverse(config_.arm, x_m_, q_)) {
      fault_ = false;
      admittance_.reset(tool_.position_m, tool_.orientation);
    }
  } else {
    // the admittance controller: F_in is the sensor's wrench, plus -F_master when coupled
    const Vec3 f_in = sensor_.force_N + blend_ * coupling_.slave_force_N;
    const Vec3 t_in = sensor_.torque_Nm + blend_ * coupling_.slave_torque_Nm;
    admittance_.step(x_m_.position_m, x_m_.orientation, f_in, t_in, dt);
    if (const auto q = slave_inverse(config_.arm, ArmPose(admittance_.position_m(), admittance_.orientation()), q_)) {
      q_cmd_ = *q;
    } else {
      fault_ = true;  // out of reach: hold where the arm is
      q_cmd_ = q_;
      admittance_.reset(tool_.position_m, tool_.orientation);
    }
  }

  // the arm's joint servo, toward the commanded joints
  const double follow = 1.0 - std::exp(-dt / config_.servo_time_constant_s);
  const double step_max = config_.joint_speed_rad_s * dt;
  // a speed limit shared by all joints, so a move that outruns it keeps its
  // path (joint by joint the tool would swing off it)
  Joints6 step{};
  double over = 1.0;
  for (std::size_t i = 0; i < 6; ++i) {
    step[i] = follow * (q_cmd_[i] - q_[i]);
    over = std::max(over, std::abs(step[i]) / step_max);
  }
  for (std::size_t i = 0; i < 6; ++i) q_[i] += step[i] / over;
  const ArmPose before = tool_;
  tool_ = slave_forward(config_.arm, q_);
  v_tool_ = (tool_.position_m - before.position_m) / dt;
  w_tool_ = rotation_log((tool_.orientation * before.orientation.conjugate()).normalized()) / dt;

  // the tissue on the needle, and the sensor at its tip
  NeedleTip needle;
  needle.tip_m = tool_.position_m;
  needle.axis = tool_.orientation * Vec3::UnitX();
  needle.velocity_m_s = v_tool_;
  tissue_force_ = phantom_.update(needle);
  publish_holes();
  Vec3 noise_f, noise_t;
  for (int i = 0; i < 3; ++i) {
    noise_f[i] = config_.sensor_noise_N * noise_(noise_rng_);
    noise_t[i] = config_.sensor_noise_Nm * noise_(noise_rng_);
  }
  const double a = low_pass_factor(dt, config_.sensor_cutoff_Hz);
  sensor_.force_N += a * (tissue_force_.force_N + noise_f - sensor_.force_N);
  sensor_.torque_Nm += a * (tissue_force_.torque_Nm + noise_t - sensor_.torque_Nm);

  if (fault_) return Wrench{};  // a fault: no force on the hand
  // what the master displays: the sensor's wrench (Fig. 6), or F_master (Fig. 7)
  const Vec3 f = (1.0 - blend_) * sensor_.force_N + blend_ * coupling_.master_force_N;
  const Vec3 t = (1.0 - blend_) * sensor_.torque_Nm + blend_ * coupling_.master_torque_Nm;
  return Wrench{config_.force_gain * f, dof_ >= 5 ? Vec3(config_.torque_gain * t) : Vec3::Zero()};
}

void NeedleScene::annotate(engine::HapticSnapshot& s) const {
  s.scene_value = tissue_force_.depth_m;
  s.figures[0] = tissue_force_.dimple_m;
  s.figures[1] = tissue_force_.layer;
  for (int i = 0; i < 3; ++i) {
    s.figures[static_cast<std::size_t>(2 + i)] = sensor_.force_N[i];
    s.figures[static_cast<std::size_t>(5 + i)] = sensor_.torque_Nm[i];
  }
  s.figures[8] = static_cast<double>(phantom_.holes().size());
  s.figures[9] = blend_;
  const ArmLinks l = slave_links(config_.arm, q_);
  set_body(s.bodies[0], tool_.position_m, tool_.orientation);
  set_body(s.bodies[1], l.shoulder.position_m, l.shoulder.orientation);
  set_body(s.bodies[2], l.elbow.position_m, l.elbow.orientation);
  set_body(s.bodies[3], l.wrist.position_m, l.wrist.orientation);
  set_body(s.bodies[4], l.flange.position_m, l.flange.orientation);
  set_body(s.bodies[5], x_m_.position_m, x_m_.orientation);
  set_body(s.bodies[6], admittance_.position_m(), admittance_.orientation());
  s.params[kScheme] = static_cast<double>(scheme_);
  s.params[kTranslationScale] = config_.translation_scale;
  s.params[kRotationK] = config_.rotation_k;
  s.params[kForceGain] = config_.force_gain;
  s.params[kTorqueGain] = config_.torque_gain;
  s.params[kStiffness] = config_.admittance.stiffness.force;
  s.params[kDamping] = config_.admittance.damping.force;
  s.params[kStiffnessMoment] = config_.admittance.stiffness.moment;
  s.params[kDampingMoment] = config_.admittance.damping.moment;
  s.params[kCouplingStiffness] = config_.coupling.stiffness.force;
  s.params[kCouplingDamping] = config_.coupling.damping.force;
  s.params[kCouplingStiffnessMoment] = config_.coupling.stiffness.moment;
  s.params[kCouplingDampingMoment] = config_.coupling.damping.moment;
  s.params[kMass] = config_.admittance.mass.force;
  s.params[kSensorCutoff] = config_.sensor_cutoff_Hz;
  s.params[kSensorNoise] = config_.sensor_noise_N;
}

void NeedleScene::draw(const engine::HapticSnapshot& s, engine::DrawList& d) const {
  const TissueConfig& t = config_.tissue;
  const Eigen::Quaternionf none = Eigen::Quaternionf::Identity();
  const float half = static_cast<float>(t.half_size_m), top = static_cast<float>(t.surface_z_m);
  const float skin = static_cast<float>(t.layers[0].thickness_m);
  const Vec3f centre(static_cast<float>(t.centre_m.x()), static_cast<float>(t.centre_m.y()), 0.0f);
  d.bounds_centre = Vec3f(0.15f, 0.0f, 0.2f);
  d.bounds_radius_m = 0.55f;
  d.light_direction = Vec3f(0.5f, 0.3f, 1.0f).normalized();
  d.background = Colour(0.2f, 0.21f, 0.24f, 1.0f);

  // the table, the arm's base on it
  d.add(Primitive::kBox, pose_matrix(Vec3f(0.15f, 0.0f, -0.015f), none, Vec3f(0.9f, 0.7f, 0.03f)),
        Colour(0.45f, 0.38f, 0.3f, 1.0f));
  const Colour arm(0.86f, 0.83f, 0.74f, 1.0f), joint(0.35f, 0.36f, 0.4f, 1.0f);
  const Vec3 shoulder = to_f(s.bodies[1].position).cast<double>();
  const Vec3 elbow = to_f(s.bodies[2].position).cast<double>(), wrist = to_f(s.bodies[3].position).cast<double>();
  const Vec3 flange = to_f(s.bodies[4].position).cast<double>(), tip = to_f(s.bodies[0].position).cast<double>();
  const Vec3 column_top(0.0, 0.0, config_.arm.base_height_m);
  link(d, Vec3::Zero(), column_top, 0.055f, arm);
  link(d, column_top, shoulder, 0.035f, joint);
  link(d, shoulder, elbow, 0.03f, arm);
  link(d, elbow, wrist, 0.024f, arm);
  link(d, wrist, flange, 0.016f, joint);
  for (const Vec3& p : {shoulder, elbow, wrist})
    d.add(Primitive::kSphere, pose_matrix(p.cast<float>(), none, Vec3f::Constant(0.036f)), joint);
  // the needle: a holder at the flange, a steel shaft, a bevelled tip
  const Vec3 axis = (tip - flange).normalized();
  link(d, flange, flange + 0.02 * axis, 0.008f, Colour(0.2f, 0.4f, 0.75f, 1.0f));
  // the shaft above the skin; below it, drawn after the phantom's translucent
  // layers so it shows through them (an x-ray of the inserted part)
  const Colour steel(0.3f, 0.34f, 0.42f, 1.0f);
  const Vec3 shaft_top = flange + 0.02 * axis;
  Vec3 entry = tip;
  const double surface = t.surface_z_m;
  if (tip.z() < surface && shaft_top.z() > surface) entry = tip + (surface - tip.z()) / (shaft_top - tip).z() * (shaft_top - tip);
  link(d, shaft_top, entry, 0.0012f, steel);

  // the phantom: translucent wax, the skin's sides, the skin's surface dimpled under the needle
  const float wax = top - skin;
  d.add(Primitive::kBox, pose_matrix(centre + Vec3f(0, 0, 0.5f * wax), none, Vec3f(2 * half, 2 * half, wax)),
        Colour(0.93f, 0.8f, 0.45f, 0.4f));
  d.add(Primitive::kBox, pose_matrix(centre + Vec3f(0, 0, wax + 0.45f * skin), none,
                                     Vec3f(2 * half + 0.0004f, 2 * half + 0.0004f, 0.9f * skin)),
        Colour(0.86f, 0.55f, 0.5f, 0.8f));
  const double dimple = s.figures[0];
  const float spacing = 2.0f * half / static_cast<float>(kGrid - 1);
  const float reach = static_cast<float>(0.004 + 2.5 * dimple);  // the dimple's width grows with its depth
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i) {
      const float x = centre.x() - half + spacing * static_cast<float>(i);
      const float y = centre.y() - half + spacing * static_cast<float>(j);
      const float r2 = (Vec3f(x, y, 0) - Vec3f(static_cast<float>(tip.x()), static_cast<float>(tip.y()), 0)).squaredNorm();
      skin_grid_.heights[static_cast<std::size_t>(j * kGrid + i)] =
          dimple > 0.0 ? -static_cast<float>(dimple) * std::exp(-r2 / (reach * reach)) : 0.0f;
    }
  engine::update_grid_mesh(skin_grid_, skin_mesh_);
  d.add_surface(skin_mesh_, pose_matrix(centre + Vec3f(0, 0, top), none), Colour(0.88f, 0.6f, 0.55f, 0.5f));
  // the holes: dark marks where the skin was punctured
  // as many as the snapshot knew of (the haptic thread may be ahead of the frame)
  const std::size_t holes =
      std::min(static_cast<std::size_t>(std::max(0.0, s.figures[8])), hole_count_.load(std::memory_order_acquire));
  for (std::size_t h = 0; h < holes; ++h) {
    const Vec3f at(hole_xy_[2 * h].load(std::memory_order_relaxed), hole_xy_[2 * h + 1].load(std::memory_order_relaxed),
                   top + 0.0003f);
    d.add(Primitive::kCylinder, pose_matrix(at, none, Vec3f(0.0016f, 0.0016f, 0.0004f)),
          Colour(0.45f, 0.12f, 0.12f, 1.0f), false);
  }
  if ((entry - tip).norm() > 1e-5) link(d, entry, tip, 0.0012f, Colour(0.15f, 0.2f, 0.45f, 0.9f));
  // the master's commanded tip (green) and the admittance's reference (blue)
  d.add(Primitive::kSphere, pose_matrix(to_f(s.bodies[5].position), none, Vec3f::Constant(0.003f)),
        Colour(0.2f, 0.85f, 0.3f, 0.6f), false);
  d.add(Primitive::kSphere, pose_matrix(to_f(s.bodies[6].position), none, Vec3f::Constant(0.0025f)),
        Colour(0.25f, 0.5f, 0.95f, 0.6f), false);
  // the sensor's force on the needle, 2 cm per newton, from the tip
  const Vec3f f(static_cast<float>(s.figures[2]), static_cast<float>(s.figures[3]), static_cast<float>(s.figures[4]));
  d.arrow(tip.cast<float>(), 0.02f * f, Colour(0.9f, 0.2f, 0.15f, 1.0f), 0.0012f);
  const Vec3f tau(static_cast<float>(s.figures[5]), static_cast<float>(s.figures[6]), static_cast<float>(s.figures[7]));
  d.torque_arrow(tip.cast<float>(), tau, 0.02f, 0.012f, Colour(0.2f, 0.8f, 0.35f, 1.0f));
}

void NeedleScene::home_camera(engine::OrbitCamera& c) const {
  const TissueConfig& t = config_.tissue;
  // from the operator's side, a little to the right, the phantom large and the arm behind it
  c.target = Vec3f(static_cast<float>(t.centre_m.x()) - 0.02f, static_cast<float>(t.centre_m.y()),
                   static_cast<float>(t.surface_z_m) + 0.03f);
  c.distance_m = 0.3f;
  c.yaw_rad = 0.45f;
  c.pitch_rad = 0.2f;
}

std::string NeedleScene::overlay(const engine::HapticSnapshot& s) const {
  char line[160];
  if (s.faults & engine::kFaultSlave) {
    std::snprintf(line, sizeof line,
                  "SLAVE HOLDING: target out of reach\nbring the master back to the needle, or press button 1");
    return line;
  }
  const int layer = static_cast<int>(s.figures[1]);
  const char* where = s.figures[0] > 0.0 ? "pressing on the skin"
                      : layer == 0       ? "in the skin"
                      : layer == 1       ? "in the wax"
                                         : "above the phantom";
  const bool coupled = s.params[kScheme] >= 0.5;
  std::snprintf(line, sizeof line, "%s   depth %.1f mm\nsensor %.2f N   holes %d   %s", where, 1e3 * s.scene_value,
                std::hypot(s.figures[2], s.figures[3], s.figures[4]), static_cast<int>(s.figures[8]),
                coupled ? "coupled" : "uncoupled");
  return line;
}

}  // namespace falconry::scenes
