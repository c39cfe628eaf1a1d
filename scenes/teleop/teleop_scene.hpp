// A scene run across a teleoperation link with both ends in this process:
// the master's end on the device's tick, the slave's end driving the scene,
// and an impaired pipe each way between them (engine/link_impairment.hpp),
// all on the haptic thread and the one clock, so a run on the simulated
// clock is the same every time. The scene is the slave's: its view, its
// frame, its gains and its record are what the window and the experiments
// show, with the link's figures beside them (the snapshot's `link`). With a
// direct channel and no impairment it is the scene on one machine, one tick
// of delay each way.
#pragma once

#include <functional>
#include <memory>

#include "engine/link_impairment.hpp"
#include "engine/teleop_channel.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_kind.hpp"

namespace falconry::scenes {

struct TeleopLinkOptions {
  engine::ChannelSettings channel{};
  engine::Impairment impairment{};  // the same on each way (the seeds differ)
};

class TeleopScene final : public Scene {
 public:
  TeleopScene(std::unique_ptr<Scene> slave, const TeleopLinkOptions& options);
  Scene& slave() { return *slave_; }
  const Scene& slave() const { return *slave_; }
  const engine::MasterEndpoint& master_end() const { return master_; }
  const engine::SlaveEndpoint& slave_end() const { return slave_end_; }

  std::string name() const override { return slave_->name(); }
  std::string title() const override;
  const std::vector<ParamSpec>& params() const override { return slave_->params(); }
  ParamValues values() const override { return slave_->values(); }
  void apply(const ParamValues& values) override { slave_->apply(values); }
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  void rendered(const Wrench& wrench) override;
  void annotate(engine::HapticSnapshot& snapshot) const override;
  std::uint32_t faults() const override;
  double stored_energy_J() const override { return slave_->stored_energy_J(); }
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override {
    slave_->draw(snapshot, frame);
  }
  void home_camera(engine::OrbitCamera& camera) const override { slave_->home_camera(camera); }
  std::string overlay(const engine::HapticSnapshot& snapshot) const override;
  MouseMapping mouse(const ParamValues& live) const override { return slave_->mouse(live); }
  void attach(int degrees_of_freedom) override;

 private:
  std::unique_ptr<Scene> slave_;
  TeleopLinkOptions options_;
  engine::MasterEndpoint master_;
  engine::SlaveEndpoint slave_end_;
  engine::ImpairedPipe<engine::MasterPacket> to_slave_;
  engine::ImpairedPipe<engine::SlavePacket> to_master_;
  int dof_ = 3;
  Nanos now_{0};
  double t_s_ = 0.0, dt_s_ = 0.0;
};

// The settings of a scene that runs inside another (an end of a link): the
// scene's own (every key as it has them), and what wraps the scene it makes.
class WrappedSettings final : public SceneSettings {
 public:
  using Wrap = std::function<std::unique_ptr<Scene>(std::unique_ptr<Scene>)>;
  WrappedSettings(std::unique_ptr<SceneSettings> scene, Wrap wrap) : scene_(std::move(scene)), wrap_(std::move(wrap)) {}
  const std::vector<ParamSpec>& specs() const override { return scene_->specs(); }
  double get(std::size_t i) const override { return scene_->get(i); }
  void set(std::size_t i, double value) override { scene_->set(i, value); }
  std::string check() const override { return scene_->check(); }
  std::unique_ptr<Scene> make() const override { return wrap_(scene_->make()); }
  std::unique_ptr<SceneSettings> clone() const override {
    return std::make_unique<WrappedSettings>(scene_->clone(), wrap_);
  }

 private:
  std::unique_ptr<SceneSettings> scene_;
  Wrap wrap_;
};

// `scene`'s kind with its scenes made by `wrap`, the link's columns added to its view's
SceneKind wrapped_kind(const SceneKind& scene, const std::string& title, WrappedSettings::Wrap wrap);

// `scene` run across a link: its name, file and view, the link's columns
// added; its player plays the slave's scene
SceneKind teleop_kind(const SceneKind& scene, const TeleopLinkOptions& options);

// the status line of a link's end, for the overlay and the terminal
std::string link_line(const engine::LinkFigures& link);

// the link's CSV columns (link_delay_s, link_lost, ...)
std::vector<engine::SnapshotField> link_fields();

}  // namespace falconry::scenes
