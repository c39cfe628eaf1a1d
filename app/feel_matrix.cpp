#include "app/feel_matrix.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "app/session.hpp"
#include "core/rotation.hpp"
#include "devices/emulation/operator_hand.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/needle/needle_player.hpp"
#include "scenes/registry.hpp"
#include "scenes/wall/virtual_wall.hpp"
#include "scenes/wall/wall_scene.hpp"

namespace falconry::app {

Spectrum spectrum(const std::vector<Vec3>& x, double dt_s) {
  Spectrum s;
  const auto half = static_cast<std::size_t>(std::lround(0.0165 / dt_s));
  if (x.size() < 2 * half + 2) return s;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double power = 0.0, lf = 0.0, hf = 0.0;
  std::size_t n = 0;
  Vec3 window = Vec3::Zero();
  for (std::size_t j = 0; j <= 2 * half; ++j) window += x[j];
  for (std::size_t i = half; i + half < x.size(); ++i) {
    if (i > half) window += x[i + half] - x[i - half - 1];
    const Vec3 smooth = window / static_cast<double>(2 * half + 1);
    hf += (x[i] - smooth).squaredNorm();
    lf += (smooth - mean).squaredNorm();
    power += x[i].squaredNorm();
    ++n;
  }
  s.rms = std::sqrt(power / static_cast<double>(n));
  s.buzz = std::sqrt(hf / static_cast<double>(n));
  s.share = hf + lf > 0.0 ? hf / (hf + lf) : 0.0;  // of the varying part's power: 0 to 1
  return s;
}

const char* to_string(FeelHand h) {
  switch (h) {
    case FeelHand::kStill: return "still";
    case FeelHand::kScripted: return "scripted";
    case FeelHand::kSoft: return "soft";
    case FeelHand::kFirm: return "firm";
  }
  return "?";
}

const std::vector<FeelHand>& feel_hands() {
  static const std::vector<FeelHand> all{FeelHand::kStill, FeelHand::kScripted, FeelHand::kSoft, FeelHand::kFirm};
  return all;
}

bool buzzes(const FeelResult& r) {
  return (r.force_buzz_share > kBuzzShare && r.force_buzz_N > kBuzzFloor_N) ||
         (r.torque_buzz_share > kBuzzShare && r.torque_buzz_Nm > kBuzzFloor_Nm);
}

const std::vector<FeelCase>& feel_cases() {
  static const std::vector<FeelCase> all = [] {
    std::vector<FeelCase> v;
    for (const std::string& s : scenes::scene_names()) {
      if (s == scenes::NeedleScene::kName) {
        v.push_back({s, "uncoupled"});
        v.push_back({s, "coupled"});
      } else {
        v.push_back({s, ""});
      }
    }
    return v;
  }();
  return all;
}

const std::vector<std::string>& feel_devices() {
  static const std::vector<std::string> all{"emulated", "emulated-dual-falcon", "emulated-falcon-wrist"};
  return all;
}

FeelResult run_feel(const FeelCase& c, const std::string& device, FeelHand hand, double seconds, double rate_hz) {
  const std::string& scene = c.scene;
  FeelResult r;
  r.scene = c.label();
  r.device = device;
  r.hand = to_string(hand);
  SessionOptions so;
  so.clock = "simulated";
  so.request_realtime = false;
  so.config.rate_hz = rate_hz;
  so.write_csv = false;
  so.keep_every = 1;
  so.hand = hand == FeelHand::kFirm ? devices::firm_hand() : devices::soft_hand();
  const bool needle = scene == scenes::NeedleScene::kName;
  if (needle && hand == FeelHand::kScripted) seconds = scenes::needle_plan_seconds(scenes::NeedlePlan{});
  so.duration = from_seconds(seconds);
  switch (hand) {
    case FeelHand::kStill: so.script = [](double) { return devices::HandPose(); }; break;
    case FeelHand::kScripted: so.scripted = true; break;
    case FeelHand::kSoft:
    case FeelHand::kFirm: {
      // to 4 N past the shipped wall's plane, through this grip's spring
      const double press_m = -scenes::VirtualWallParams{}.offset_m + 4.0 / so.hand.grip.stiffness_N_m;
      so.script = devices::exploring_pose(press_m);
      break;
    }
  }
  if (!c.scheme.empty()) {
    const double coupled = c.scheme == "coupled" ? 1.0 : 0.0;
    so.adjust_settings = [coupled](scenes::SceneSettings& s) { s.set(*s.find("teleoperation.scheme"), coupled); };
  }
  Session session(so);
  if (!session.open(scene, device, r.error)) return r;
  if (session.wait_started() != SessionPhase::kRunning) {
    r.error = session.message();
    return r;
  }
  while (session.running()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  session.close();
  const std::vector<engine::HapticSnapshot>& rows = session.kept();
  r.ticks = static_cast<int>(rows.size());
  if (rows.empty()) {
    r.error = "no ticks kept";
    return r;
  }
  const double dt = 1.0 / rate_hz;
  std::vector<Vec3> force, torque;
  int limited = 0;
  double energy = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const engine::HapticSnapshot& s = rows[i];
    limited += (s.faults & engine::kFaultLimited) != 0;
    // power into the hand: the device's force on the tool's motion, and its torque on the tool's turning
    Vec3 omega = Vec3::Zero();
    if (i > 0) {
      const auto& a = rows[i - 1].orientation_wxyz;
      const auto& b = s.orientation_wxyz;
      const Eigen::Quaterniond qa(a[0], a[1], a[2], a[3]), qb(b[0], b[1], b[2], b[3]);
      omega = rotation_log((qb * qa.conjugate()).normalized()) / dt;
    }
    energy += (s.force_N.dot(s.tool_velocity_m_s) + s.torque_Nm.dot(omega)) * dt;
    r.max_energy_J = std::max(r.max_energy_J, energy);
    if (s.t_s < 1.0) continue;
    force.push_back(s.force_N);
    torque.push_back(s.torque_Nm);
  }
  r.energy_J = energy;
  r.limited_fraction = static_cast<double>(limited) / static_cast<double>(rows.size());
  const Spectrum f = spectrum(force, dt), t = spectrum(torque, dt);
  r.force_rms_N = f.rms;
  r.force_buzz_N = f.buzz;
  r.force_buzz_share = f.share;
  r.torque_rms_Nm = t.rms;
  r.torque_buzz_Nm = t.buzz;
  r.torque_buzz_share = t.share;
  if (scene == scenes::BallBeamScene::kName) {
    r.falls = engine::read_view<scenes::BallBeamView>(rows.back()).falls;
    for (const engine::HapticSnapshot& s : rows)
      if (!engine::read_view_member(s, &scenes::BallBeamView::waiting)) {
        r.ball_dropped = true;
        break;
      }
  }
  if (needle) {
    r.insertions = r.insertions_in_wax = 0;
    std::int32_t last_layer = -1;
    bool wax = false;
    for (const engine::HapticSnapshot& s : rows) {
      const std::int32_t layer = engine::read_view_member(s, &scenes::NeedleView::layer);
      if (last_layer < 0 && layer >= 0) {
        ++r.insertions;
        wax = false;
      }
      if (layer == 1 && !wax) {
        wax = true;
        ++r.insertions_in_wax;
      }
      last_layer = layer;
      const double depth = engine::read_view_member(s, &scenes::NeedleView::depth_m);
      r.deepest_m = std::max(r.deepest_m, depth);
      if (layer >= 0 && s.force_N.norm() > r.peak_force_N) {
        r.peak_force_N = s.force_N.norm();
        r.peak_depth_m = depth;
      }
    }
  }
  if (scene == scenes::WallScene::kName) {
    double sum = 0.0;
    int n = 0;
    for (const engine::HapticSnapshot& s : rows)
      if (std::abs(engine::read_view_member(s, &scenes::WallView::penetration_m) - kWallProbe_m) < 0.2e-3) {
        sum += s.force_N.norm();
        ++n;
      }
    if (n > 0) r.wall_force_at_probe_N = sum / n;
  }
  return r;
}

}  // namespace falconry::app
