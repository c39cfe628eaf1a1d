// A layered tissue phantom for needle insertion (seed 000, section 6: artificial
// skin over soft wax), after the force model of Okamura, Simone and O'Leary,
// "Force modeling for needle insertion into soft tissue" (IEEE TBME 51(10),
// 2004): the force on the needle is the sum of
//   - a nonlinear stiffness before a layer's surface is punctured,
//     f = k1 z + k2 z^2 on the surface pushed in by z, until f reaches the
//     layer's puncture force;
//   - friction along the inserted shaft, per metre of shaft in each layer,
//     with a Karnopp stick band: inside |v| < band the force is viscous up to
//     the stick force (an impedance display cannot know the applied force a
//     true Karnopp model needs, so the band is a steep slope to it), outside
//     it is Coulomb plus viscous;
//   - a cutting force at the tip while it advances into uncut tissue.
// An inserted needle resists lateral motion and rotation: each piece of
// inserted shaft is pulled back toward the path it cut, with a stiffness per
// metre of shaft, which gives both a force and a torque.
//
// Punctures are remembered: a hole where the surface gave way, and how deep
// its track goes. Entering within a hole's radius meets no surface stiffness
// and no cutting until past the old track's end; a new site meets both.
//
// Frame: z up; the skin's surface is the plane z = surface_z over a square of
// half_size_m; the needle points down into it. Every default is chosen (of the
// order of a silicone skin over paraffin wax, puncture near 1.5 N after a few
// millimetres of dimpling), not measured and not taken from the paper's fits.
#pragma once

#include <array>
#include <vector>

#include "core/eigen_types.hpp"

namespace falconry::scenes {

struct TissueLayer {
  double thickness_m = 0.002;
  // the surface before puncture: f = k1 z + k2 z^2
  double k1_N_m = 300.0;
  double k2_N_m2 = 6.0e4;
  double puncture_N = 1.5;  // 0: no surface to puncture (the layer is entered at once)
  // shaft friction per metre of shaft in this layer
  double coulomb_in_N_m = 60.0;   // while inserting (C_p)
  double coulomb_out_N_m = 50.0;  // while withdrawing (C_n)
  double viscous_N_s_m2 = 200.0;  // b, per metre of shaft
  double stick_N_m = 80.0;        // D, the most that sticking holds, per metre of shaft
  double stick_band_m_s = 0.004;  // |v| below this: stuck (see needle.toml)
  double cutting_N = 0.4;         // at the tip, advancing into uncut tissue
  double lateral_N_m2 = 3.0e4;    // per metre of shaft, per metre off the path
  double damping_N_s_m = 2.0;     // along the needle, while the surface is pushed in
};

struct TissueConfig {
  double surface_z_m = 0.0;
  Vec2 centre_m = Vec2::Zero();
  double half_size_m = 0.06;
  double hole_radius_m = 0.0015;  // a new entry this close to a hole goes through it
  std::array<TissueLayer, 2> layers{};
};

// artificial skin over soft wax, the defaults
TissueConfig skin_over_wax();

struct NeedleTip {
  Vec3 tip_m = Vec3::Zero();
  Vec3 axis = -Vec3::UnitZ();  // unit, along the shaft toward the tip
  Vec3 velocity_m_s = Vec3::Zero();
};

struct TissueForce {
  Vec3 force_N = Vec3::Zero();    // on the needle, world
  Vec3 torque_Nm = Vec3::Zero();  // on the needle about its tip, world
  double depth_m = 0.0;           // of the tip below the surface (0 outside)
  double dimple_m = 0.0;          // how far the surface is pushed in (before puncture)
  int layer = -1;                 // the tip's layer, -1 outside
  bool in_contact = false;
};

struct Hole {
  Vec2 at_m = Vec2::Zero();
  double track_depth_m = 0.0;  // how deep its track has been cut
};

class TissuePhantom {
 public:
  // the holes remembered (reserved up front: the haptic thread never
  // allocates); a puncture past these is felt but not remembered
  static constexpr std::size_t kMaxHoles = 256;

  explicit TissuePhantom(const TissueConfig& config = skin_over_wax());

  // one tick: the force of the tissue on the needle for its pose and motion
  TissueForce update(const NeedleTip& needle);
  const std::vector<Hole>& holes() const { return holes_; }
  const TissueConfig& config() const { return config_; }

 private:
  double layer_top(int i) const;  // depth of layer i's top below the surface
  double friction_per_m(const TissueLayer& l, double v) const;

  TissueConfig config_;
  std::vector<Hole> holes_;
  bool inserted_ = false;  // the needle touches the phantom
  int hole_ = -1;          // the hole it is in, once one exists
  Vec3 entry_ = Vec3::Zero();
  Vec3 path_ = -Vec3::UnitZ();  // the direction of the track it cuts
  std::array<bool, 2> punctured_{};
};

}  // namespace falconry::scenes
