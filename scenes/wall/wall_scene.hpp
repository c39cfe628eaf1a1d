// The virtual wall (virtual_wall.hpp) as a scene: a translucent slab you push
// into, the tool as a ball that turns red in contact, the rendered force as an
// arrow, and a floor to throw shadows on.
#pragma once

#include "scenes/scene.hpp"
#include "scenes/scene_kind.hpp"
#include "scenes/wall/virtual_wall.hpp"

namespace falconry::scenes {

// the wall's parameters (the defaults are VirtualWallParams'), in this order
const std::vector<Param<VirtualWallParams>>& wall_params();
enum WallParam : std::size_t { kWallStiffness, kWallDamping, kWallOffset };

// what a frame and the record need of the wall
struct WallView {
  double penetration_m = 0.0;  // > 0 inside the wall
  double offset_m = 0.0;       // where the wall is
};

class WallScene final : public TableScene<VirtualWallParams> {
 public:
  explicit WallScene(const VirtualWallParams& wall = {});
  static constexpr const char* kName = "wall";  // on the command line
  static constexpr const char* kTitle = "virtual wall";
  std::string name() const override { return kName; }
  std::string title() const override { return kTitle; }
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  void annotate(engine::HapticSnapshot& snapshot) const override;
  double stored_energy_J() const override { return stored_J_; }
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override;
  void home_camera(engine::OrbitCamera& camera) const override;
  std::optional<engine::PassivityCheck> passivity(const ParamValues& values, double period_s,
                                                  double hand_damping_N_s_m) const override;

  const VirtualWallParams& wall() const { return config_; }

 private:
  double penetration_m_ = 0.0;
  double stored_J_ = 0.0;
};

SceneKind wall_kind();

}  // namespace falconry::scenes
