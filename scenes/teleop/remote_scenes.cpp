#include "scenes/teleop/remote_scenes.hpp"

#include <cmath>
#include <cstring>

namespace falconry::scenes {

std::vector<std::string> keys_of(const Scene& s) {
  std::vector<std::string> keys;
  for (const ParamSpec& p : s.params()) keys.push_back(p.key);
  return keys;
}

ParamValues apply_by_key(const Scene& scene, ParamValues live, const std::vector<std::string>& keys,
                         const std::vector<double>& values) {
  const std::vector<ParamSpec>& specs = scene.params();
  for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i)
    for (std::size_t j = 0; j < specs.size() && j < live.size(); ++j)
      if (keys[i] == specs[j].key && std::isfinite(values[i])) live[j] = specs[j].clamp(values[i]);
  return live;
}

// --- the master's end ---

RemoteMasterScene::RemoteMasterScene(std::unique_ptr<Scene> shown, engine::net::DdsEndpoint& link,
                                     const TeleopLinkOptions& o)
    : shown_(std::move(shown)), link_(link), options_(o), master_(o.channel), out_(o.impairment, 1) {
  link_.set_param_keys(keys_of(*shown_));
}

std::string RemoteMasterScene::title() const {
  return shown_->title() + ", remote (" + engine::to_string(options_.channel.kind) + ")";
}

void RemoteMasterScene::apply(const ParamValues& values) {
  shown_->apply(values);
  // the set as the table clamps it, so both ends hold the same values
  link_.send_params(shown_->values(), master_.session());
}

Wrench RemoteMasterScene::tick(const devices::DeviceSample& sample, double t_s, double dt) {
  const Nanos now = from_seconds(t_s);
  now_ = now;
  engine::SlavePacket p;
  while (link_.take(p)) {
    master_.receive(p, now);
    slave_faults_ = p.faults;
  }
  have_view_ = link_.take_view(view_.data(), view_.size()) || have_view_;
  // from the slave's first answer, as the slave's scene sees the master from its first packet
  if (master_.monitor().ever()) shown_->follow(sample, dt);
  return master_.tick(sample, dof_, now, dt);
}

void RemoteMasterScene::rendered(const Wrench& w) {
  master_.rendered(w);
  out_.push(master_.outgoing(), now_);
  out_.deliver(now_, [&](const engine::MasterPacket& q) { link_.send(q); });
}

void RemoteMasterScene::annotate(engine::HapticSnapshot& s) const {
  shown_->annotate(s);
  if (have_view_) std::memcpy(s.scene_view.data(), view_.data(), view_.size());
  s.link = engine::link_figures(master_, now_);
}

std::uint32_t RemoteMasterScene::faults() const {
  const bool down = master_.monitor().ever() && master_.link_down(now_);
  return (down ? engine::kFaultLink : 0u) | (slave_faults_ & engine::kFaultSlave);
}

std::string RemoteMasterScene::overlay(const engine::HapticSnapshot& s) const {
  return (have_view_ ? shown_->overlay(s) + "\n" : std::string()) + link_line(s.link);
}

// --- the slave's end ---

RemoteSlaveScene::RemoteSlaveScene(std::unique_ptr<Scene> scene, engine::net::DdsEndpoint& link,
                                   const TeleopLinkOptions& o)
    : scene_(std::move(scene)), link_(link), options_(o), slave_end_(o.channel), out_(o.impairment, 3) {}

std::string RemoteSlaveScene::title() const {
  return scene_->title() + ", for a remote master (" + engine::to_string(options_.channel.kind) + ")";
}

Wrench RemoteSlaveScene::tick(const devices::DeviceSample&, double t_s, double dt) {
  const Nanos now = from_seconds(t_s);
  now_ = now;
  engine::MasterPacket p;
  while (link_.take(p)) slave_end_.receive(p, now);
  ++tick_;
  const devices::DeviceSample& command = slave_end_.command(now, dt);
  if (!command.valid) return Wrench{};
  if (!dof_attached_) {
    scene_->attach(slave_end_.degrees_of_freedom());
    dof_attached_ = true;
  }
  const Wrench back = scene_->tick(command, t_s, dt);
  const RemoteState r = scene_->remote_state();
  slave_end_.returned(back, r.tool_position_m, r.tool_orientation, r.joints_rad, scene_->faults(), now, dt);
  out_.push(slave_end_.outgoing(), now);
  out_.deliver(now, [&](const engine::SlavePacket& q) { link_.send(q, r.has_coupling ? &r.coupling : nullptr); });
  if (tick_ % engine::net::kViewEvery == 0) {
    scene_->annotate(view_);
    link_.send_view(scene_->name(), view_.scene_view.data(), view_.scene_view.size());
  }
  // the slave drives no device of its own
  return Wrench{};
}

void RemoteSlaveScene::annotate(engine::HapticSnapshot& s) const {
  scene_->annotate(s);
  s.link = engine::link_figures(slave_end_, now_);
}

std::uint32_t RemoteSlaveScene::faults() const {
  const bool down = slave_end_.monitor().ever() && slave_end_.monitor().down(now_);
  return scene_->faults() | (down ? engine::kFaultLink : 0u);
}

std::string RemoteSlaveScene::overlay(const engine::HapticSnapshot& s) const {
  return scene_->overlay(s) + "\n" + link_line(s.link);
}

LinkDevice::LinkDevice() { sample_.valid = true; }

devices::DeviceStatus LinkDevice::write(const Vec3& force_N, const Vec3& torque_Nm) {
  output_.force_N = force_N;
  output_.torque_Nm = torque_Nm;
  return devices::DeviceStatus::ok;
}

SceneKind remote_master_kind(const SceneKind& scene, engine::net::DdsEndpoint& link, const TeleopLinkOptions& o) {
  engine::net::DdsEndpoint* l = &link;
  return wrapped_kind(scene, scene.title + ", remote", [l, o](std::unique_ptr<Scene> s) {
    return std::make_unique<RemoteMasterScene>(std::move(s), *l, o);
  });
}

SceneKind remote_slave_kind(const SceneKind& scene, engine::net::DdsEndpoint& link, const TeleopLinkOptions& o) {
  engine::net::DdsEndpoint* l = &link;
  SceneKind k = wrapped_kind(scene, scene.title + ", for a remote master", [l, o](std::unique_ptr<Scene> s) {
    return std::make_unique<RemoteSlaveScene>(std::move(s), *l, o);
  });
  k.player = nullptr;
  return k;
}

}  // namespace falconry::scenes
