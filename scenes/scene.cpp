#include "scenes/scene.hpp"

#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/wall/wall_scene.hpp"

namespace falconry::scenes {

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> names{"wall", "ball-beam", "needle"};
  return names;
}

std::unique_ptr<Scene> make_scene(const std::string& name, const SceneSettings& settings) {
  if (name == "wall") return std::make_unique<WallScene>(settings.wall);
  if (name == "ball-beam") return std::make_unique<BallBeamScene>(settings.ball_beam);
  if (name == "needle") return std::make_unique<NeedleScene>(settings.needle);
  return nullptr;
}

engine::Mat4f body_matrix(const engine::SnapshotBody& b, const engine::Vec3f& scale) {
  const Eigen::Quaternionf q(b.orientation_wxyz[0], b.orientation_wxyz[1], b.orientation_wxyz[2], b.orientation_wxyz[3]);
  return engine::pose_matrix(engine::Vec3f(b.position[0], b.position[1], b.position[2]), q.normalized(), scale);
}

void set_body(engine::SnapshotBody& b, const Vec3& p, const Eigen::Quaterniond& q) {
  for (int i = 0; i < 3; ++i) b.position[i] = static_cast<float>(p[i]);
  b.orientation_wxyz[0] = static_cast<float>(q.w());
  b.orientation_wxyz[1] = static_cast<float>(q.x());
  b.orientation_wxyz[2] = static_cast<float>(q.y());
  b.orientation_wxyz[3] = static_cast<float>(q.z());
}

}  // namespace falconry::scenes
