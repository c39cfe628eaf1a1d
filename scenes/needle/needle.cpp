#include "scenes/needle/needle.hpp"

#include "scenes/needle/needle_player.hpp"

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

constexpr double kRateCutoffHz = 30.0;  // the master's velocity and angular velocity filter
// the scene takes its home once the master has been this slow this long (chosen)
constexpr double kHomeStill_m_s = 0.005;
constexpr double kHomeAfter_s = 0.2;
constexpr double kHomeWaitAtMost_s = 1.0;
constexpr int kGrid = 97;                // the skin's surface, vertices per side

// a rod from a to b
void link(engine::DrawList& d, const Vec3& a, const Vec3& b, float radius, const Colour& colour) {
  d.rod(a.cast<float>(), b.cast<float>(), radius, colour);
}

}  // namespace

NeedleScene::NeedleScene(const NeedleConfig& c)
    : TableScene(needle_params(), c), phantom_(c.tissue), admittance_(c.admittance),
      tool_home_(Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitY())) {
  blend_ = config_.scheme == TeleoperationScheme::kCoupled ? 1.0 : 0.0;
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

void NeedleScene::applied() { admittance_.set_params(config_.admittance); }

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

bool NeedleScene::take_home(const devices::DeviceSample& s, double dt) {
  if (homed_) return true;
  // home once the master has been held still a moment: a hand still
  // settling (an emulated one blending in after homing, a person taking
  // hold) would otherwise set the home off where it comes to rest, and
  // every site after it with it, toward the edge of the device's reach
  still_s_ = s.velocity_m_s.norm() < kHomeStill_m_s ? still_s_ + dt : 0.0;
  waited_s_ += dt;
  // a hand that never rests still gets its home after a second
  if (still_s_ < kHomeAfter_s && waited_s_ < kHomeWaitAtMost_s) return false;
  home(s, false);
  return true;
}

Wrench NeedleScene::tick(const devices::DeviceSample& s, double, double dt) {
  if (!take_home(s, dt)) return Wrench{};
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
  const double want = config_.scheme == TeleoperationScheme::kCoupled ? 1.0 : 0.0;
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

RemoteState NeedleScene::remote_state() const {
  RemoteState r{tool_.position_m, tool_.orientation, q_, true, {}};
  engine::CouplingInfo& c = r.coupling;
  c.scheme = static_cast<std::uint8_t>(config_.scheme);
  c.share = blend_;
  c.master_target_m = x_m_.position_m;
  c.master_target_q = x_m_.orientation;
  c.reference_m = admittance_.position_m();
  c.reference_q = admittance_.orientation();
  c.tool_m = tool_.position_m;
  c.tool_q = tool_.orientation;
  c.sensor_force_N = sensor_.force_N;
  c.sensor_torque_Nm = sensor_.torque_Nm;
  c.depth_m = tissue_force_.depth_m;
  return r;
}

void NeedleScene::annotate(engine::HapticSnapshot& s) const {
  annotate_params(s);
  NeedleView v;
  v.depth_m = tissue_force_.depth_m;
  v.dimple_m = tissue_force_.dimple_m;
  v.layer = tissue_force_.layer;
  v.scheme = static_cast<std::int32_t>(config_.scheme);
  v.coupling_share = blend_;
  for (int i = 0; i < 3; ++i) {
    v.sensor_force_N[static_cast<std::size_t>(i)] = sensor_.force_N[i];
    v.sensor_torque_Nm[static_cast<std::size_t>(i)] = sensor_.torque_Nm[i];
  }
  const ArmLinks l = slave_links(config_.arm, q_);
  v.tip = body_pose(tool_.position_m, tool_.orientation);
  v.shoulder = body_pose(l.shoulder.position_m, l.shoulder.orientation);
  v.elbow = body_pose(l.elbow.position_m, l.elbow.orientation);
  v.wrist = body_pose(l.wrist.position_m, l.wrist.orientation);
  v.flange = body_pose(l.flange.position_m, l.flange.orientation);
  v.master_target = body_pose(x_m_.position_m, x_m_.orientation);
  v.reference = body_pose(admittance_.position_m(), admittance_.orientation());
  const auto& holes = phantom_.holes();
  v.holes = static_cast<std::uint32_t>(holes.size());
  for (std::size_t h = 0; h < holes.size() && h < kDrawnHoles; ++h)
    v.hole_xy[h] = {static_cast<float>(holes[h].at_m.x()), static_cast<float>(holes[h].at_m.y())};
  engine::write_view(s, v);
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
  const NeedleView v = engine::read_view<NeedleView>(s);
  const Vec3 shoulder = body_position(v.shoulder), elbow = body_position(v.elbow), wrist = body_position(v.wrist);
  const Vec3 flange = body_position(v.flange), tip = body_position(v.tip);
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
  const double dimple = v.dimple_m;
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
  for (std::size_t h = 0; h < v.holes && h < kDrawnHoles; ++h) {
    const Vec3f at(v.hole_xy[h][0], v.hole_xy[h][1], top + 0.0003f);
    d.add(Primitive::kCylinder, pose_matrix(at, none, Vec3f(0.0016f, 0.0016f, 0.0004f)),
          Colour(0.45f, 0.12f, 0.12f, 1.0f), false);
  }
  if ((entry - tip).norm() > 1e-5) link(d, entry, tip, 0.0012f, Colour(0.15f, 0.2f, 0.45f, 0.9f));
  // the master's commanded tip (green) and the admittance's reference (blue)
  d.add(Primitive::kSphere, pose_matrix(body_position(v.master_target).cast<float>(), none, Vec3f::Constant(0.003f)),
        Colour(0.2f, 0.85f, 0.3f, 0.6f), false);
  d.add(Primitive::kSphere, pose_matrix(body_position(v.reference).cast<float>(), none, Vec3f::Constant(0.0025f)),
        Colour(0.25f, 0.5f, 0.95f, 0.6f), false);
  // the sensor's force on the needle, 2 cm per newton, from the tip
  const Vec3f f = Eigen::Map<const Vec3>(v.sensor_force_N.data()).cast<float>();
  d.arrow(tip.cast<float>(), 0.02f * f, Colour(0.9f, 0.2f, 0.15f, 1.0f), 0.0012f);
  const Vec3f tau = Eigen::Map<const Vec3>(v.sensor_torque_Nm.data()).cast<float>();
  d.torque_arrow(tip.cast<float>(), tau, 0.02f, 0.012f, Colour(0.2f, 0.8f, 0.35f, 1.0f));
}

void NeedleScene::home_camera(engine::OrbitCamera& c) const {
  const TissueConfig& t = config_.tissue;
  // from the operator's side, a little to the right, the phantom large and the arm behind it
  c.home(Vec3f(static_cast<float>(t.centre_m.x()) - 0.02f, static_cast<float>(t.centre_m.y()),
               static_cast<float>(t.surface_z_m) + 0.03f),
         0.3f, 0.45f, 0.2f);
}

std::string NeedleScene::overlay(const engine::HapticSnapshot& s) const {
  char line[160];
  if (s.faults & engine::kFaultSlave) {
    std::snprintf(line, sizeof line,
                  "SLAVE HOLDING: target out of reach\nbring the master back to the needle, or press button 1");
    return line;
  }
  const NeedleView v = engine::read_view<NeedleView>(s);
  const int layer = v.layer;
  const char* where = v.dimple_m > 0.0 ? "pressing on the skin"
                      : layer == 0       ? "in the skin"
                      : layer == 1       ? "in the wax"
                                         : "above the phantom";
  const bool coupled = v.scheme == static_cast<std::int32_t>(TeleoperationScheme::kCoupled);
  std::snprintf(line, sizeof line, "%s   depth %.1f mm\nsensor %.2f N   holes %d   %s", where, 1e3 * v.depth_m,
                std::hypot(v.sensor_force_N[0], v.sensor_force_N[1], v.sensor_force_N[2]), static_cast<int>(v.holes),
                coupled ? "coupled" : "uncoupled");
  return line;
}

std::string check_needle(const NeedleConfig& v) {
  const double bottom = v.tissue.layers[0].thickness_m + v.tissue.layers[1].thickness_m;
  if (v.tissue.surface_z_m < bottom - 1e-12)
    return "the phantom's layers (" + std::to_string(bottom) + " m) are thicker than its top is high "
           "(phantom.surface_z_m = " + std::to_string(v.tissue.surface_z_m) + " m): it would stand below the table";
  // the arm must reach the needle's home, and the phantom's bottom under its
  // middle and under the corners of the experiment's grid of sites (24 mm out)
  const NeedleScene probe(v);
  const Vec3 home = probe.needle_home_m();
  const Vec3 down(0, 0, v.home_above_m + bottom);
  const double corner = 2.0 * NeedlePlan{}.spacing_m;
  const std::pair<const char*, Vec3> targets[] = {
      {"the needle's home over the phantom", home},
      {"the phantom's bottom under its middle", home - down},
      {"the phantom's bottom under a corner site", home - down + Vec3(corner, corner, 0)},
      {"the phantom's bottom under a corner site", home - down + Vec3(corner, -corner, 0)},
      {"the phantom's bottom under a corner site", home - down + Vec3(-corner, corner, 0)},
      {"the phantom's bottom under a corner site", home - down + Vec3(-corner, -corner, 0)},
  };
  for (const auto& [what, at] : targets) {
    if (probe.joints_for(at)) continue;
    return std::string("the arm cannot reach ") + what + " (" + std::to_string(at.x()) + ", " + std::to_string(at.y()) +
           ", " + std::to_string(at.z()) +
           " m) with the needle pointing down; move the phantom (phantom.centre_x_m, phantom.surface_z_m) nearer the arm";
  }
  return {};
}

SceneKind needle_kind() {
  SceneKind k;
  k.name = NeedleScene::kName;
  k.title = NeedleScene::kTitle;
  k.summary = "seed 000's teleoperation: a slave arm's needle into skin over wax, both schemes";
  k.file = "scenes/needle.toml";
  k.defaults = [] { return std::make_unique<TypedSettings<NeedleConfig, NeedleScene>>(needle_params(), check_needle); };
  k.player = [](Scene& scene) {
    NeedlePlan plan;
    plan.penetrations = 1000;  // as many as the run has time for
    return needle_player(static_cast<NeedleScene&>(scene), plan);
  };
  using V = NeedleView;
  k.view_fields = {view_column("depth_m", &V::depth_m), view_column("dimple_m", &V::dimple_m),
                   view_column("layer", &V::layer), view_column("scheme", &V::scheme),
                   view_column("coupling_share", &V::coupling_share)};
  add_view_columns(k.view_fields, "sensor_f", "_N", &V::sensor_force_N);
  add_view_columns(k.view_fields, "sensor_tau", "_Nm", &V::sensor_torque_Nm);
  k.view_fields.push_back(view_column("holes", &V::holes));
  return k;
}

}  // namespace falconry::scenes
