#include "scenes/wall/wall_scene.hpp"

namespace falconry::scenes {

using engine::Colour;
using engine::Primitive;
using engine::Vec3f;

namespace {
enum Param : std::size_t { kStiffness, kDamping, kOffset };
constexpr float kFloorZ = -0.09f;       // below the Falcon's workspace
constexpr float kForceScale = 0.012f;   // metres of arrow per newton
}  // namespace

ParamValues seed_values(const Scene& scene) {
  ParamValues v{};
  const auto& p = scene.params();
  for (std::size_t i = 0; i < p.size() && i < v.size(); ++i) v[i] = p[i].seed;
  return v;
}

WallScene::WallScene(const VirtualWallParams& wall) : wall_(wall) {
  // seeds: the configured wall (assets/config/falconry.toml); bounds: what a
  // Falcon renders at all (CHAI3D rates it 3000 N/m at 1 kHz; above, the
  // passivity check in the panel says so)
  params_ = {
      {"stiffness_N_m", "stiffness [N/m]", wall.stiffness_N_m, 0.0, 6000.0},
      {"damping_N_s_m", "damping [N s/m]", wall.damping_N_s_m, 0.0, 40.0},
      {"offset_m", "wall position [m]", wall.offset_m, -0.05, 0.05},
  };
}

void WallScene::apply(const ParamValues& v) {
  wall_.stiffness_N_m = v[kStiffness];
  wall_.damping_N_s_m = v[kDamping];
  wall_.offset_m = v[kOffset];
}

Wrench WallScene::tick(const devices::DeviceSample& s, double, double) {
  const WallContact c = wall_force(wall_, s.position_m, s.velocity_m_s);
  penetration_m_ = c.penetration_m;
  return Wrench{c.force_N, Vec3::Zero()};
}

void WallScene::annotate(engine::HapticSnapshot& s) const {
  s.scene_value = penetration_m_;
  s.params[kStiffness] = wall_.stiffness_N_m;
  s.params[kDamping] = wall_.damping_N_s_m;
  s.params[kOffset] = wall_.offset_m;
}

void WallScene::draw(const engine::HapticSnapshot& s, engine::DrawList& d) const {
  using engine::pose_matrix;
  const Eigen::Quaternionf none = Eigen::Quaternionf::Identity();
  d.bounds_centre = Vec3f(0, 0, -0.02f);
  d.bounds_radius_m = 0.2f;
  d.add(Primitive::kPlane, pose_matrix(Vec3f(0, 0, kFloorZ), none, Vec3f(0.5f, 0.5f, 1)), Colour(0.55f, 0.57f, 0.6f, 1));
  // the wall: the half space behind normal . p = offset, drawn as a slab
  const Vec3f n = Vec3f::UnitX();  // the wall's normal: toward the user
  const float offset = static_cast<float>(s.params[kOffset]);
  const float thickness = 0.02f;
  d.add(Primitive::kBox,
        pose_matrix(n * (offset - 0.5f * thickness) + Vec3f(0, 0, 0.5f * (kFloorZ + 0.002f + 0.08f)), none,
                    Vec3f(thickness, 0.16f, 0.08f - kFloorZ - 0.002f)),
        Colour(0.35f, 0.55f, 0.85f, 0.55f));
  // the tool, red in contact
  const Vec3f p = s.tool_position_m.cast<float>();
  const bool touching = s.scene_value > 0.0;
  d.add(Primitive::kSphere, pose_matrix(p, none, Vec3f::Constant(0.006f)),
        touching ? Colour(0.9f, 0.15f, 0.1f, 1) : Colour(0.95f, 0.65f, 0.15f, 1));
  // the handle hangs down from the tool point, turned with the device's orientation
  const Eigen::Quaternionf q(static_cast<float>(s.orientation_wxyz[0]), static_cast<float>(s.orientation_wxyz[1]),
                             static_cast<float>(s.orientation_wxyz[2]), static_cast<float>(s.orientation_wxyz[3]));
  const Vec3f axis = q * -Vec3f::UnitZ();
  d.rod(p + 0.005f * axis, p + 0.055f * axis, 0.003f, Colour(0.25f, 0.25f, 0.28f, 1));
  d.arrow(p, kForceScale * s.force_N.cast<float>(), Colour(0.95f, 0.2f, 0.6f, 1), 0.0015f);
  d.torque_arrow(p, s.torque_Nm.cast<float>(), 0.25f, 0.02f, Colour(0.2f, 0.85f, 0.4f, 1));
}

void WallScene::home_camera(engine::OrbitCamera& c) const {
  c.target = Vec3f(0, 0, -0.02f);
  c.distance_m = 0.38f;
  c.yaw_rad = 0.75f;  // from the user's side and to the right, so the wall is seen edge-on-ish
  c.pitch_rad = 0.45f;
}

}  // namespace falconry::scenes
