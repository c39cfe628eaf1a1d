// A virtual environment as the app runs it: a haptic part (the wrench for the
// device's pose, at the haptic rate, on the haptic thread) and a visual part
// (a frame drawn from a snapshot, on the render thread). The two share nothing
// but the snapshot, so the render thread never touches what the haptic thread
// is changing. Gains are named parameters with seed values and bounds; the UI
// publishes a whole set, the haptic thread takes it at a tick boundary.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "devices/haptic_device.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/draw_list.hpp"
#include "engine/haptic_task.hpp"
#include "engine/safety.hpp"
#include "engine/snapshot.hpp"
#include "scenes/ball_beam/ball_beam_config.hpp"
#include "scenes/needle/needle_config.hpp"
#include "scenes/wall/virtual_wall.hpp"

namespace falconry::scenes {

struct SceneParam {
  std::string key;    // TOML key of presets: "stiffness_N_m"
  std::string label;  // the panel's
  double seed = 0.0;  // the starting value: the seed paper's, or Falconry's chosen default
  double min = 0.0;
  double max = 1.0;
};

inline constexpr std::size_t kMaxSceneParams = engine::kSnapshotParams;
using engine::ParamValues;

// The haptic part is the engine's task (apply, tick, annotate, faults, on
// the haptic thread); annotate writes the scene's state that the frame
// needs, and its live gains.
class Scene : public engine::HapticTask {
 public:
  virtual std::string name() const = 0;  // as on the command line
  virtual std::string title() const = 0;
  virtual const std::vector<SceneParam>& params() const = 0;

  // --- render thread ---
  virtual void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const = 0;
  virtual void home_camera(engine::OrbitCamera& camera) const = 0;
  // a line for the corner of the screen (a score), or nothing
  virtual std::string overlay(const engine::HapticSnapshot&) const { return {}; }
  // before the loop starts: what the device can sense (3: position only)
  virtual void attach(int /*degrees_of_freedom*/) {}
};

// a snapshot body's pose as floats, for drawing
engine::Mat4f body_matrix(const engine::SnapshotBody& body, const engine::Vec3f& scale);
void set_body(engine::SnapshotBody& body, const Vec3& position_m, const Eigen::Quaterniond& orientation);

// the seed values of a scene's parameters
ParamValues seed_values(const Scene& scene);

const std::vector<std::string>& scene_names();
struct SceneSettings {
  VirtualWallParams wall{};
  BallBeamConfig ball_beam{};
  NeedleConfig needle{};
};
// nullptr for an unknown name
std::unique_ptr<Scene> make_scene(const std::string& name, const SceneSettings& settings = {});

}  // namespace falconry::scenes
