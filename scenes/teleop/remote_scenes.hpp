// The two ends of a teleoperation link in two processes (on one machine or
// two), over DDS (engine/net/dds_link.hpp), each a scene its runtime ticks:
//
//   RemoteMasterScene  on the master's machine: the device's loop runs here;
//                      it sends the master's pose and renders the slave's
//                      wrench through the channel. Its frame is the slave
//                      scene's, drawn from the view the slave publishes; its
//                      gains are the slave scene's, sent to it whole.
//   RemoteSlaveScene   beside the slave (the virtual environment): it runs
//                      the scene on the master's pose through the channel and
//                      sends back its wrench; its own device is a LinkDevice
//                      (nothing to drive: the force goes to the master).
//
// The impairment, when there is one, is added on top of the real link, on
// each end's way out: give it to both ends to impair both ways.
#pragma once

#include <memory>
#include <string>

#include "engine/net/dds_link.hpp"
#include "scenes/teleop/teleop_scene.hpp"

namespace falconry::scenes {

class RemoteMasterScene final : public Scene {
 public:
  RemoteMasterScene(std::unique_ptr<Scene> shown, engine::net::DdsEndpoint& link, const TeleopLinkOptions& options);
  const engine::MasterEndpoint& master_end() const { return master_; }
  // the scene's copy beside the master (its frame, its gains, and what its
  // follow() keeps of the master's samples once the slave answers)
  Scene& shown() { return *shown_; }

  std::string name() const override { return shown_->name(); }
  std::string title() const override;
  const std::vector<ParamSpec>& params() const override { return shown_->params(); }
  ParamValues values() const override { return shown_->values(); }
  // the gains go to the slave, whole (reliable: a set is never half there)
  void apply(const ParamValues& values) override;
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  void rendered(const Wrench& wrench) override;
  void annotate(engine::HapticSnapshot& snapshot) const override;
  std::uint32_t faults() const override;
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override {
    shown_->draw(snapshot, frame);
  }
  void home_camera(engine::OrbitCamera& camera) const override { shown_->home_camera(camera); }
  std::string overlay(const engine::HapticSnapshot& snapshot) const override;
  MouseMapping mouse(const ParamValues& live) const override { return shown_->mouse(live); }
  void attach(int degrees_of_freedom) override { dof_ = degrees_of_freedom; }

 private:
  std::unique_ptr<Scene> shown_;  // for its frame, its gains' table and its overlay: never ticked, only followed
  engine::net::DdsEndpoint& link_;
  TeleopLinkOptions options_;
  engine::MasterEndpoint master_;
  engine::ImpairedPipe<engine::MasterPacket> out_;  // the impairment, on the way out
  int dof_ = 3;
  Nanos now_{0};
  // the newest view from the slave, for the frame (the haptic thread's)
  std::array<std::byte, engine::kSceneViewBytes> view_{};
  bool have_view_ = false;
  std::uint32_t slave_faults_ = 0;
};

class RemoteSlaveScene final : public Scene {
 public:
  RemoteSlaveScene(std::unique_ptr<Scene> scene, engine::net::DdsEndpoint& link, const TeleopLinkOptions& options);
  const engine::SlaveEndpoint& slave_end() const { return slave_end_; }
  Scene& scene() { return *scene_; }

  std::string name() const override { return scene_->name(); }
  std::string title() const override;
  const std::vector<ParamSpec>& params() const override { return scene_->params(); }
  ParamValues values() const override { return scene_->values(); }
  void apply(const ParamValues& values) override { scene_->apply(values); }
  // the device's sample is not used: the command is the master's
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  void annotate(engine::HapticSnapshot& snapshot) const override;
  std::uint32_t faults() const override;
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override {
    scene_->draw(snapshot, frame);
  }
  void home_camera(engine::OrbitCamera& camera) const override { scene_->home_camera(camera); }
  std::string overlay(const engine::HapticSnapshot& snapshot) const override;

 private:
  std::unique_ptr<Scene> scene_;
  engine::net::DdsEndpoint& link_;
  TeleopLinkOptions options_;
  engine::SlaveEndpoint slave_end_;
  engine::ImpairedPipe<engine::SlavePacket> out_;
  Nanos now_{0};
  int tick_ = 0;
  engine::HapticSnapshot view_{};  // the scene's annotation, for the view it publishes
  bool dof_attached_ = false;
};

// A device that is not there: the slave's end of a link has no hardware. It
// reads a still, valid pose and renders nothing (its 6 degrees of freedom
// take every torque the scene makes, for the record).
class LinkDevice final : public devices::SampledDevice {
 public:
  LinkDevice();
  std::string name() const override { return "the link (no device)"; }
  int degrees_of_freedom() const override { return 6; }
  Status start(Clock&, const devices::StartProgress&) override { return Status::ok(); }
  void stop() override {}
  devices::DeviceStatus read(Nanos) override { return devices::DeviceStatus::ok; }
  devices::DeviceStatus write(const Vec3& force_N, const Vec3& torque_Nm) override;
};

// a scene's live parameter keys, in ParamValues order
std::vector<std::string> keys_of(const Scene& scene);
// `live` with each of `keys` the scene has set to its value (clamped to its
// bounds; a key it does not have, or a value that is not finite, left out)
ParamValues apply_by_key(const Scene& scene, ParamValues live, const std::vector<std::string>& keys,
                         const std::vector<double>& values);

// `scene` as either end of a link over `link`: the scene's name, file and
// view, the link's columns added
SceneKind remote_master_kind(const SceneKind& scene, engine::net::DdsEndpoint& link, const TeleopLinkOptions& options);
SceneKind remote_slave_kind(const SceneKind& scene, engine::net::DdsEndpoint& link, const TeleopLinkOptions& options);

}  // namespace falconry::scenes
