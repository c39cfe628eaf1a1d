#include "scenes/wall/wall_scene.hpp"

namespace falconry::scenes {

using engine::Colour;
using engine::Primitive;
using engine::Vec3f;

namespace {
constexpr float kFloorZ = -0.09f;      // below the Falcon's workspace
constexpr float kForceScale = 0.012f;  // metres of arrow per newton

}  // namespace

const std::vector<Param<VirtualWallParams>>& wall_params() {
  using P = Param<VirtualWallParams>;
  static const std::vector<P> table = {
      {{"stiffness_N_m", "stiffness", "N/m", 0.0, 12000.0, Origin::chosen,
        "under CHAI3D's 3000 N/m rating for a Falcon at 1 kHz; the bound four times that, past where the emulated "
        "Falcon held by the mouse's firm hand buzzes at 1 kHz (between 6400 and 9050 N/m, measured by falconry demo "
        "zwidth --hand firm), so the guided demo can find the buzz; the panel's passivity line (Colgate and "
        "Schenkel's bound, for the emulated hand's damping, or the 4 N s/m a relaxed hand adds on a real device) says "
        "whether the gains are passive at the loop's rate"},
       FALCONRY_FIELD(VirtualWallParams, stiffness_N_m)},
      {{"damping_N_s_m", "damping", "N s/m", 0.0, 40.0, Origin::chosen,
        "only while in contact and only against motion into the wall, so leaving it never feels sticky; it counts in "
        "full against the passivity bound (b > KT/2 + |B|), so 2 leaves the shipped wall passive at 1 kHz (5 did not)"},
       FALCONRY_FIELD(VirtualWallParams, damping_N_s_m)},
      {{"offset_m", "wall position", "m", -0.05, 0.05, Origin::chosen,
        "the plane x = offset in the device frame (x toward the user), within the Falcon's reach"},
       FALCONRY_FIELD(VirtualWallParams, offset_m)},
  };
  return table;
}

WallScene::WallScene(const VirtualWallParams& wall) : TableScene(wall_params(), wall) {}

Wrench WallScene::tick(const devices::DeviceSample& s, double, double) {
  const WallContact c = wall_force(config_, s.position_m, s.velocity_m_s);
  penetration_m_ = c.penetration_m;
  stored_J_ = c.stored_energy_J;
  return Wrench{c.force_N, Vec3::Zero()};
}

void WallScene::annotate(engine::HapticSnapshot& s) const {
  annotate_params(s);
  engine::write_view(s, WallView{penetration_m_, config_.offset_m});
}

std::optional<engine::PassivityCheck> WallScene::passivity(const ParamValues& v, double period_s,
                                                          double hand_damping_N_s_m) const {
  return engine::passivity(v[kWallStiffness], v[kWallDamping], period_s, hand_damping_N_s_m);
}

void WallScene::draw(const engine::HapticSnapshot& s, engine::DrawList& d) const {
  using engine::pose_matrix;
  const WallView view = engine::read_view<WallView>(s);
  const Eigen::Quaternionf none = Eigen::Quaternionf::Identity();
  d.bounds_centre = Vec3f(0, 0, -0.02f);
  d.bounds_radius_m = 0.2f;
  d.add(Primitive::kPlane, pose_matrix(Vec3f(0, 0, kFloorZ), none, Vec3f(0.5f, 0.5f, 1)), Colour(0.55f, 0.57f, 0.6f, 1));
  // the wall: the half space behind normal . p = offset, drawn as a slab
  const Vec3f n = Vec3f::UnitX();  // the wall's normal: toward the user
  const float offset = static_cast<float>(view.offset_m);
  const float thickness = 0.02f;
  d.add(Primitive::kBox,
        pose_matrix(n * (offset - 0.5f * thickness) + Vec3f(0, 0, 0.5f * (kFloorZ + 0.002f + 0.08f)), none,
                    Vec3f(thickness, 0.16f, 0.08f - kFloorZ - 0.002f)),
        Colour(0.35f, 0.55f, 0.85f, 0.55f));
  // the tool, red in contact
  const Vec3f p = s.tool_position_m.cast<float>();
  const bool touching = view.penetration_m > 0.0;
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
  // from the user's side and to the right, so the wall is seen edge-on-ish
  c.home(Vec3f(0, 0, -0.02f), 0.38f, 0.75f, 0.45f);
}

SceneKind wall_kind() {
  SceneKind k;
  k.name = WallScene::kName;
  k.title = WallScene::kTitle;
  k.summary = "a stiff plane pushed into, the classic first haptic scene";
  k.file = "scenes/wall.toml";
  k.defaults = [] { return std::make_unique<TypedSettings<VirtualWallParams, WallScene>>(wall_params()); };
  k.player = [](Scene&) { return devices::PoseTrajectory(devices::scripted_pose); };
  k.view_fields = {view_column("penetration_m", &WallView::penetration_m)};
  return k;
}

}  // namespace falconry::scenes
