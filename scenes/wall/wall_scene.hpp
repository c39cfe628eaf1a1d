// The virtual wall (scenes/virtual_wall) as a scene: a translucent slab you
// push into, the tool as a ball that turns red in contact, the rendered force
// as an arrow, and a floor to throw shadows on.
#pragma once

#include "scenes/scene.hpp"
#include "scenes/wall/virtual_wall.hpp"

namespace falconry::scenes {

class WallScene final : public Scene {
 public:
  explicit WallScene(const VirtualWallParams& wall = {});
  std::string name() const override { return "wall"; }
  std::string title() const override { return "virtual wall"; }
  const std::vector<SceneParam>& params() const override { return params_; }
  void apply(const ParamValues& values) override;
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  void annotate(engine::HapticSnapshot& snapshot) const override;
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override;
  void home_camera(engine::OrbitCamera& camera) const override;

  const VirtualWallParams& wall() const { return wall_; }

 private:
  std::vector<SceneParam> params_;
  VirtualWallParams wall_;  // the haptic thread's
  double penetration_m_ = 0.0;
};

}  // namespace falconry::scenes
