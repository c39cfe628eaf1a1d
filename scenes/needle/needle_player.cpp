#include "scenes/needle/needle_player.hpp"

#include <algorithm>
#include <memory>

#include "core/rotation.hpp"
#include "scenes/needle/needle.hpp"

namespace falconry::scenes {

namespace {

constexpr int kGridSide = 5;

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

double travel_m(const NeedlePlan& p) { return p.above_m + p.depth_m; }

double penetration_seconds(const NeedlePlan& p) {
  return p.move_s + travel_m(p) / p.insert_m_s + p.hold_s + travel_m(p) / p.withdraw_m_s;
}

// the commanded tip and the needle's lean at `t` since the plan began: each
// insertion goes in along its needle, from above_m over the skin to depth_m
// under it (along a leaning needle, a little less deep)
struct Command {
  Vec3 tip;
  Eigen::Quaterniond tilt;
};

Command plan_command(const NeedleScene& scene, const NeedlePlan& p, double t) {
  const Vec3 down(0, 0, -1);
  Command from{scene.needle_home_m(), Eigen::Quaterniond::Identity()};
  t -= p.settle_s;
  if (t < 0.0) return from;
  auto start_of = [&](int i) -> Vec3 { return needle_site(scene, p, i) - p.above_m * (needle_tilt(p, i) * down); };
  // straight to the insertion under way (a long run makes thousands)
  const int first = std::min(p.penetrations, static_cast<int>(t / penetration_seconds(p)));
  if (first > 0) {
    from = {start_of(first - 1), needle_tilt(p, first - 1)};
    t -= first * penetration_seconds(p);
  }
  for (int i = first; i < p.penetrations; ++i) {
    const Eigen::Quaterniond tilt = needle_tilt(p, i);
    const Vec3 axis = tilt * down, start = start_of(i);
    if (t < p.move_s) {
      const double u = smoothstep(t / p.move_s);
      return {from.tip + u * (start - from.tip), from.tilt.slerp(u, tilt)};
    }
    t -= p.move_s;
    const double down_s = travel_m(p) / p.insert_m_s;
    if (t < down_s) return {start + p.insert_m_s * t * axis, tilt};
    t -= down_s;
    const Vec3 deepest = start + travel_m(p) * axis;
    if (t < p.hold_s) return {deepest, tilt};
    t -= p.hold_s;
    const double back = travel_m(p) / p.withdraw_m_s;
    if (t < back) return {deepest - p.withdraw_m_s * t * axis, tilt};
    t -= back;
    from = {start, tilt};
  }
  return from;
}

}  // namespace

double needle_plan_seconds(const NeedlePlan& p) {
  return 2.0 * p.settle_s + p.penetrations * penetration_seconds(p);
}

Eigen::Quaterniond needle_tilt(const NeedlePlan& p, int i) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(i % 2 ? p.tilt_rad : 0.0, -Vec3::UnitY()));
}

Vec3 needle_site(const NeedleScene& scene, const NeedlePlan& p, int i) {
  const TissueConfig& t = scene.config().tissue;
  Vec3 site(t.centre_m.x(), t.centre_m.y(), t.surface_z_m);
  if (p.same_site) return site;
  // rows of five from the centre toward -y (left), the rows toward -x (away
  // from the user): the stylus then moves each Falcon's grip away from the
  // user-side edge of its spherical constraint (Falcon 1's +x, Falcon 2's +y
  // in the device frame, about 10 mm from home), never toward it. A grid
  // centred on the phantom took the third insertion over Falcon 2's edge.
  const int k = i % (kGridSide * kGridSide);
  const int row = k / kGridSide, col = k % kGridSide;
  site.x() -= row * p.spacing_m;
  site.y() -= col * p.spacing_m;
  return site;
}

devices::PoseTrajectory needle_player(NeedleScene& scene, const NeedlePlan& plan) {
  struct Start {
    double t0 = -1.0;
  };
  auto start = std::make_shared<Start>();
  return [&scene, plan, start](double t) {
    // still at the device's centre until the scene has taken its home
    if (!scene.homed()) return devices::HandPose();
    if (start->t0 < 0.0) start->t0 = t;
    const Command c = plan_command(scene, plan, t - start->t0);
    // the hand turned by the lean's k-th root: the scene scales it by k
    const Eigen::Quaterniond hand =
        quaternion_power(c.tilt, 1.0 / scene.config().rotation_k) * scene.master_home_orientation();
    return devices::HandPose(scene.hand_for_target(c.tip), hand.normalized());
  };
}

}  // namespace falconry::scenes
