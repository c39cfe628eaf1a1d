// Needle insertion by teleoperation (seed 000, sections 5 and 6): the device
// is the master of a six-axis slave arm that holds a needle over a two-layer
// phantom (artificial skin over soft wax). Each tick:
//
//   master pose --translation scaling, quaternion rotation scaling (k)--> x_m
//   admittance controller (Table 1):  M x_c'' + B x_c' + K (x_c - x_m) = F_in
//   arm: inverse kinematics of x_c, a joint servo toward it, the needle's tip
//        where the joints put it (forward kinematics)
//   tissue (Okamura et al.) on the needle -> F/T sensor at the tip (noise, low-pass)
//
// Scheme "uncoupled" (Fig. 6): F_in is the sensor's wrench and the master
// displays it, scaled. Scheme "coupled" (Fig. 7): a spring-damper between x_m
// and the slave's tip gives F_master = -(K_c x_e + B_c v_e), which is
// displayed, and -F_master is added to F_in. A switch while running blends
// the coupling in (or out) over switch_s, so the hand feels no step.
//
// A target the arm cannot reach (out of its workspace, or past a joint
// limit) holds the arm where it is and raises engine::kFaultSlave; the master
// then feels no force. The arm takes the master up again when the commanded
// pose comes back near the held one, or at once on button 1 (a clutch: the
// master's present pose becomes the held pose).
//
// World frame: the device frame's axes (x toward the operator, y right, z
// up), origin on the table under the arm's base. The needle's tool frame is
// the arm's (x along the needle, toward its tip); with the master at home it
// points straight down.
//
// The scene's view (NeedleView) carries what the frame and the record need:
// the tip's depth and layer, the skin's dimple, the sensor's wrench, the arm's
// links, x_m and x_c, and the holes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>

#include "engine/render/mesh.hpp"
#include "scenes/needle/needle_config.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_kind.hpp"

namespace falconry::scenes {

// the holes a frame draws (the phantom remembers them all)
inline constexpr std::size_t kDrawnHoles = 64;

// what a frame and the record need of the insertion
struct NeedleView {
  double depth_m = 0.0;   // the tip below the skin
  double dimple_m = 0.0;  // the skin pushed in, before puncture
  std::int32_t layer = -1;  // -1 outside, 0 skin, 1 wax
  std::int32_t scheme = 0;  // the scheme set: 0 uncoupled, 1 coupled
  double coupling_share = 0.0;  // 0 uncoupled .. 1 coupled, between them while a switch blends
  std::array<double, 3> sensor_force_N{};  // on the needle, world
  std::array<double, 3> sensor_torque_Nm{};  // about the tip
  engine::SnapshotBody tip, shoulder, elbow, wrist, flange;  // the arm (see slave_links)
  engine::SnapshotBody master_target, reference;             // x_m and the admittance's x_c
  std::uint32_t holes = 0;  // made so far
  std::array<std::array<float, 2>, kDrawnHoles> hole_xy{};  // the first kDrawnHoles of them, on the skin
};

class NeedleScene final : public TableScene<NeedleConfig> {
 public:
  explicit NeedleScene(const NeedleConfig& config = {});
  static constexpr const char* kName = "needle";  // on the command line
  static constexpr const char* kTitle = "needle insertion";
  std::string name() const override { return kName; }
  std::string title() const override { return kTitle; }
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  void annotate(engine::HapticSnapshot& snapshot) const override;
  std::uint32_t faults() const override { return fault_ ? engine::kFaultSlave : 0u; }
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override;
  void home_camera(engine::OrbitCamera& camera) const override;
  std::string overlay(const engine::HapticSnapshot& snapshot) const override;
  void attach(int degrees_of_freedom) override { dof_ = degrees_of_freedom; }
  RemoteState remote_state() const override;
  void follow(const devices::DeviceSample& sample, double dt_s) override { (void)take_home(sample, dt_s); }

  // --- haptic thread (and the scripted operator, which runs there) ---
  bool homed() const { return homed_; }
  // the master's position that commands this x_m (the translation scaling, inverted)
  Vec3 hand_for_target(const Vec3& x_m) const;
  const Eigen::Quaterniond& master_home_orientation() const { return master_home_q_; }
  // where the needle's tip is at the master's home
  Vec3 needle_home_m() const;
  const ArmPose& master_target() const { return x_m_; }
  const ArmPose& slave_tool() const { return tool_; }
  const engine::AdmittanceController& admittance() const { return admittance_; }
  const engine::CouplingWrench& coupling_wrench() const { return coupling_; }  // unblended
  double coupling_blend() const { return blend_; }
  const TissueForce& tissue_force() const { return tissue_force_; }
  const Wrench& sensor() const { return sensor_; }
  const Joints6& joints() const { return q_; }
  const Vec3& master_velocity_m_s() const { return v_m_; }  // slave side, filtered
  const Vec3& slave_velocity_m_s() const { return v_tool_; }
  const TissuePhantom& phantom() const { return phantom_; }
  bool slave_fault() const { return fault_; }

  // the joints that hold the needle's tip at `tip` pointing down
  std::optional<Joints6> joints_for(const Vec3& tip) const;

 private:
  void applied() override;
  // true once homed: the home is taken where the master has been held still a moment
  bool take_home(const devices::DeviceSample& sample, double dt);
  void home(const devices::DeviceSample& sample, bool clutch);

  TissuePhantom phantom_;
  engine::AdmittanceController admittance_;
  // haptic thread state
  bool homed_ = false;
  double still_s_ = 0.0;  // how long the master has been still, before the home is taken
  double waited_s_ = 0.0;  // and how long the scene has waited for that
  int dof_ = 5;
  Eigen::Quaterniond tool_home_;  // the needle pointing down
  // the master's home, and the slave pose it commands: x_m = anchor + s (p - p_home),
  // q_m = (q q_home^-1)^k q_anchor
  Vec3 master_home_p_ = Vec3::Zero();
  Eigen::Quaterniond master_home_q_ = Eigen::Quaterniond::Identity();
  ArmPose anchor_;
  ArmPose x_m_, tool_;
  Vec3 v_m_ = Vec3::Zero(), w_m_ = Vec3::Zero();  // the master's rates, slave side
  Vec3 v_tool_ = Vec3::Zero(), w_tool_ = Vec3::Zero();
  Eigen::Quaterniond last_q_m_ = Eigen::Quaterniond::Identity();
  Joints6 q_{}, q_cmd_{};
  bool fault_ = false;
  double blend_ = 0.0;  // the coupling's share, 0..1
  engine::CouplingWrench coupling_;
  TissueForce tissue_force_;
  Wrench sensor_;
  std::mt19937 noise_rng_{0x5eed};
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::uint8_t last_buttons_ = 0;

  // render thread only: the skin's surface, rebuilt each frame
  mutable engine::HeightGrid skin_grid_;
  mutable engine::Mesh skin_mesh_;
};

// what no one bound can say: the arm reaches the phantom (its home above the
// skin, the bottom of the wax under it and under the corners of the
// experiment's grid of sites), and the phantom stands on the table; empty when sound
std::string check_needle(const NeedleConfig& config);

SceneKind needle_kind();

}  // namespace falconry::scenes
