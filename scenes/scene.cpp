#include "scenes/scene.hpp"

namespace falconry::scenes {

engine::SnapshotBody body_pose(const Vec3& p, const Eigen::Quaterniond& q) {
  engine::SnapshotBody b;
  for (int i = 0; i < 3; ++i) b.position[i] = static_cast<float>(p[i]);
  b.orientation_wxyz[0] = static_cast<float>(q.w());
  b.orientation_wxyz[1] = static_cast<float>(q.x());
  b.orientation_wxyz[2] = static_cast<float>(q.y());
  b.orientation_wxyz[3] = static_cast<float>(q.z());
  return b;
}

engine::Mat4f body_matrix(const engine::SnapshotBody& b, const engine::Vec3f& scale) {
  const Eigen::Quaternionf q(b.orientation_wxyz[0], b.orientation_wxyz[1], b.orientation_wxyz[2], b.orientation_wxyz[3]);
  return engine::pose_matrix(engine::Vec3f(b.position[0], b.position[1], b.position[2]), q.normalized(), scale);
}

Vec3 body_position(const engine::SnapshotBody& b) { return Vec3(b.position[0], b.position[1], b.position[2]); }

}  // namespace falconry::scenes
