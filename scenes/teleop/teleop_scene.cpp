#include "scenes/teleop/teleop_scene.hpp"

#include <algorithm>
#include <cstdio>

namespace falconry::scenes {

TeleopScene::TeleopScene(std::unique_ptr<Scene> slave, const TeleopLinkOptions& o)
    : slave_(std::move(slave)), options_(o), master_(o.channel), slave_end_(o.channel), to_slave_(o.impairment, 1),
      to_master_(o.impairment, 2) {}

std::string TeleopScene::title() const {
  return slave_->title() + " across a link (" + engine::to_string(options_.channel.kind) + ")";
}

void TeleopScene::attach(int dof) {
  dof_ = dof;
  slave_->attach(dof);
}

Wrench TeleopScene::tick(const devices::DeviceSample& sample, double t_s, double dt) {
  const Nanos now = from_seconds(t_s);
  now_ = now;
  to_master_.deliver(now, [&](const engine::SlavePacket& p) { master_.receive(p, now); });
  t_s_ = t_s;
  dt_s_ = dt;
  return master_.tick(sample, dof_, now, dt);
}

void TeleopScene::rendered(const Wrench& w) {
  // the master's packet goes once the device has its wrench; the slave's end
  // runs on what has arrived by now, and answers
  master_.rendered(w);
  const Nanos now = now_;
  to_slave_.push(master_.outgoing(), now);
  to_slave_.deliver(now, [&](const engine::MasterPacket& p) { slave_end_.receive(p, now); });
  const devices::DeviceSample& command = slave_end_.command(now, dt_s_);
  if (!command.valid) return;
  const Wrench back = slave_->tick(command, t_s_, dt_s_);
  const RemoteState r = slave_->remote_state();
  slave_end_.returned(back, r.tool_position_m, r.tool_orientation, r.joints_rad, slave_->faults(), now, dt_s_);
  to_master_.push(slave_end_.outgoing(), now);
}

void TeleopScene::annotate(engine::HapticSnapshot& s) const {
  slave_->annotate(s);
  s.link = engine::link_figures(master_, now_);
  s.link.drift_m = slave_end_.drift_m();
  for (int i = 0; i < 3; ++i) s.link.slave_force_now_N[static_cast<std::size_t>(i)] = slave_end_.outgoing().force_N[i];
}

std::uint32_t TeleopScene::faults() const {
  // before the first sample the link is not down, only not up yet
  const bool down = master_.monitor().ever() && master_.link_down(now_);
  return slave_->faults() | (down ? engine::kFaultLink : 0u);
}

std::string TeleopScene::overlay(const engine::HapticSnapshot& s) const {
  return slave_->overlay(s) + "\n" + link_line(s.link);
}

std::string link_line(const engine::LinkFigures& l) {
  char line[200];
  if (!l.up) {
    std::snprintf(line, sizeof line, "LINK %s: %s", l.received ? "DOWN" : "WAITING FOR THE OTHER END",
                  l.slave ? "holding the pose" : "no force");
  } else {
    std::snprintf(line, sizeof line, "link %s  delay %.2f ms  jitter %.2f ms  lost %llu  reordered %llu  age %.1f ms",
                  engine::to_string(static_cast<engine::ChannelKind>(l.channel)), 1e3 * std::max(0.0, l.delay_s),
                  1e3 * l.jitter_s, static_cast<unsigned long long>(l.lost),
                  static_cast<unsigned long long>(l.reordered), 1e3 * l.age_s);
  }
  std::string text = line;
  if (l.foreign)
    text += "  IGNORING " + std::to_string(l.foreign) + " packets from a second " + (l.slave ? "master" : "slave");
  if (l.not_followed)
    text += "  THE SLAVE FOLLOWS ANOTHER MASTER (" + std::to_string(l.not_followed) + " of its packets not used)";
  return text;
}

std::vector<engine::SnapshotField> link_fields() {
  using engine::HapticSnapshot;
  std::vector<engine::SnapshotField> f;
  f.push_back({"link_up", [](const HapticSnapshot& s) { return s.link.up ? 1.0 : 0.0; }});
  f.push_back({"link_delay_s", [](const HapticSnapshot& s) { return s.link.delay_s; }});
  f.push_back({"link_jitter_s", [](const HapticSnapshot& s) { return s.link.jitter_s; }});
  f.push_back({"link_age_s", [](const HapticSnapshot& s) { return s.link.age_s; }});
  f.push_back({"link_lost", [](const HapticSnapshot& s) { return static_cast<double>(s.link.lost); }});
  f.push_back({"link_reordered", [](const HapticSnapshot& s) { return static_cast<double>(s.link.reordered); }});
  f.push_back({"link_energy_in_J", [](const HapticSnapshot& s) { return s.link.energy_in_J; }});
  f.push_back({"link_energy_out_J", [](const HapticSnapshot& s) { return s.link.energy_out_J; }});
  f.push_back({"link_remote_in_J", [](const HapticSnapshot& s) { return s.link.remote_in_J; }});
  f.push_back({"link_held_back_N", [](const HapticSnapshot& s) { return s.link.held_back_N; }});
  f.push_back({"link_foreign", [](const HapticSnapshot& s) { return static_cast<double>(s.link.foreign); }});
  f.push_back({"link_not_followed", [](const HapticSnapshot& s) { return static_cast<double>(s.link.not_followed); }});
  f.push_back({"link_drift_m", [](const HapticSnapshot& s) { return s.link.drift_m; }});
  const char* axis[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i)
    f.push_back({std::string("link_remote_f") + axis[i] + "_N",
                 [i](const HapticSnapshot& s) { return s.link.remote_force_N[i]; }});
  return f;
}

SceneKind wrapped_kind(const SceneKind& scene, const std::string& title, WrappedSettings::Wrap wrap) {
  SceneKind k = scene;
  k.title = title;
  const auto defaults = scene.defaults;
  k.defaults = [defaults, wrap] { return std::make_unique<WrappedSettings>(defaults(), wrap); };
  for (engine::SnapshotField& f : link_fields()) k.view_fields.push_back(std::move(f));
  return k;
}

SceneKind teleop_kind(const SceneKind& scene, const TeleopLinkOptions& options) {
  SceneKind k = wrapped_kind(scene, scene.title + " across a link", [options](std::unique_ptr<Scene> s) {
    return std::make_unique<TeleopScene>(std::move(s), options);
  });
  const auto player = scene.player;
  if (player) k.player = [player](Scene& s) { return player(static_cast<TeleopScene&>(s).slave()); };
  return k;
}

}  // namespace falconry::scenes
