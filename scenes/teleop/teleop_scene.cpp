#include "scenes/teleop/teleop_scene.hpp"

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
  std::string text = slave_->overlay(s);
  char line[200];
  const engine::LinkFigures& l = s.link;
  if (!l.up) {
    std::snprintf(line, sizeof line, "\nLINK %s: no force", l.received ? "DOWN" : "WAITING FOR THE SLAVE");
  } else {
    std::snprintf(line, sizeof line, "\nlink %s  delay %.1f ms  jitter %.2f ms  lost %llu",
                  engine::to_string(static_cast<engine::ChannelKind>(l.channel)), 1e3 * l.delay_s, 1e3 * l.jitter_s,
                  static_cast<unsigned long long>(l.lost));
  }
  return text + line;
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
  f.push_back({"link_damping_N_s_m", [](const HapticSnapshot& s) { return s.link.damping_N_s_m; }});
  f.push_back({"link_drift_m", [](const HapticSnapshot& s) { return s.link.drift_m; }});
  const char* axis[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i)
    f.push_back({std::string("link_remote_f") + axis[i] + "_N",
                 [i](const HapticSnapshot& s) { return s.link.remote_force_N[i]; }});
  return f;
}

SceneKind teleop_kind(const SceneKind& scene, const TeleopLinkOptions& options) {
  SceneKind k = scene;
  k.title = scene.title + " across a link";
  const auto defaults = scene.defaults;
  k.defaults = [defaults, options] { return std::make_unique<TeleopSettings>(defaults(), options); };
  const auto player = scene.player;
  if (player) k.player = [player](Scene& s) { return player(static_cast<TeleopScene&>(s).slave()); };
  for (engine::SnapshotField& f : link_fields()) k.view_fields.push_back(std::move(f));
  return k;
}

}  // namespace falconry::scenes
