// A virtual environment as the app runs it: a haptic part (the engine's task:
// apply, tick, annotate, faults, on the haptic thread) and a visual part (a
// frame drawn from a snapshot, on the render thread). The two share nothing
// but the snapshot, which carries the scene's typed view, and the settings a
// scene is built with that no one changes while it runs. Its gains are a
// table of parameters (param_table.hpp); the UI publishes a whole set of the
// live ones, the haptic thread takes it at a tick boundary.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "devices/haptic_device.hpp"
#include "engine/haptic_task.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/draw_list.hpp"
#include "engine/safety.hpp"
#include "engine/snapshot.hpp"
#include "engine/teleop_channel.hpp"
#include "core/param_table.hpp"

namespace falconry::scenes {

inline constexpr std::size_t kMaxSceneParams = engine::kSnapshotParams;
using engine::ParamValues;

// How the window's mouse drives an emulated device's hand in a scene: the
// grip's travel and the tool's turn per pixel (times the panel's mouse
// sensitivity). The default: 60 mm of workspace in 240 px, 0.29 degrees a
// pixel (chosen).
struct MouseMapping {
  double metres_per_px = 2.5e-4;  // left-drag
  double rad_per_px = 0.005;      // right-drag
  // left-drag moves the grip in the floor plane (a 3-DOF device) and tilts
  // the tool the same way (5 and 6 DOF): the ball and beam's plate
  bool drag_tilts = false;
};

// What the slave end of a teleoperation link says of its scene besides the
// wrench (its tool's pose, its joints), as of the scene's last tick.
struct RemoteState {
  Vec3 tool_position_m = Vec3::Zero();
  Eigen::Quaterniond tool_orientation = Eigen::Quaterniond::Identity();
  std::array<double, 6> joints_rad{};
  bool has_coupling = false;  // a teleoperation scene's coupling (falconry_msgs/CouplingState)
  engine::CouplingInfo coupling{};
};

class Scene : public engine::HapticTask {
 public:
  virtual std::string name() const = 0;  // as on the command line
  virtual std::string title() const = 0;
  // the live parameters, in ParamValues order, and their values now (before
  // the loop runs: the values the scene was built with)
  virtual const std::vector<ParamSpec>& params() const = 0;
  virtual ParamValues values() const = 0;

  // --- render thread ---
  virtual void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const = 0;
  virtual void home_camera(engine::OrbitCamera& camera) const = 0;
  // a line for the corner of the screen (a score), or nothing
  virtual std::string overlay(const engine::HapticSnapshot&) const { return {}; }
  // Colgate and Brown's condition for these gains at this sample period,
  // where the scene is a spring and damper the hand touches (the wall)
  // `hand_damping_N_s_m`: b of Colgate and Schenkel's bound, the damping of what holds the tool
  virtual std::optional<engine::PassivityCheck> passivity(const ParamValues&, double /*period_s*/,
                                                          double /*hand_damping_N_s_m*/) const {
    return {};
  }
  // the mouse's resolution here at these (the snapshot's) live values (render thread)
  virtual MouseMapping mouse(const ParamValues& /*live*/) const { return {}; }
  // before the loop starts: what the device can sense (3: position only)
  virtual void attach(int /*degrees_of_freedom*/) {}
  // haptic thread, after tick(): what a link's slave end publishes of the scene
  virtual RemoteState remote_state() const { return {}; }
  // haptic thread, on a remote master, instead of tick(): the scene's copy
  // beside the master follows the master's samples in what needs no slave
  // (the needle: where it takes its home), so a scripted operator that plans
  // in the scene's space can plan there (app/teleop_delay's --remote)
  virtual void follow(const devices::DeviceSample& /*sample*/, double /*dt_s*/) {}
};

// A scene whose parameters are a table over its settings struct: params(),
// values(), apply() and the snapshot's parameters all come from the table.
template <class Config>
class TableScene : public Scene {
 public:
  TableScene(const std::vector<Param<Config>>& table, const Config& config) : config_(config), table_(table) {
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (table[i].spec.use != Use::live) continue;
      live_.push_back(i);
      live_specs_.push_back(table[i].spec);
    }
  }
  const std::vector<ParamSpec>& params() const override { return live_specs_; }
  ParamValues values() const override {
    ParamValues v{};
    for (std::size_t i = 0; i < live_.size() && i < v.size(); ++i) v[i] = table_[live_[i]].get(config_);
    return v;
  }
  // haptic thread: every value kept within its bounds
  void apply(const ParamValues& v) override {
    for (std::size_t i = 0; i < live_.size() && i < v.size(); ++i) {
      const Param<Config>& p = table_[live_[i]];
      p.set(config_, p.spec.clamp(v[i]));
    }
    applied();
  }
  const Config& config() const { return config_; }

 protected:
  // after apply(): what follows from the new values
  virtual void applied() {}
  void annotate_params(engine::HapticSnapshot& s) const { s.params = values(); }
  // a live parameter's value in `v`, by its key (a key not in the table is a bug: NaN)
  double live_value(const ParamValues& v, const std::string& key) const {
    for (std::size_t i = 0; i < live_specs_.size() && i < v.size(); ++i)
      if (live_specs_[i].key == key) return live_specs_[i].clamp(v[i]);
    return std::numeric_limits<double>::quiet_NaN();
  }

  Config config_;

 private:
  const std::vector<Param<Config>>& table_;
  std::vector<std::size_t> live_;  // table indices of the live parameters
  std::vector<ParamSpec> live_specs_;
};

// a pose for a view, and back as a matrix for drawing
engine::SnapshotBody body_pose(const Vec3& position_m, const Eigen::Quaterniond& orientation);
engine::Mat4f body_matrix(const engine::SnapshotBody& body, const engine::Vec3f& scale);
Vec3 body_position(const engine::SnapshotBody& body);

}  // namespace falconry::scenes
