#include "scenes/needle/needle_player.hpp"

#include <algorithm>
#include <memory>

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

// the commanded tip at `t` since the plan began
Vec3 plan_tip(const NeedleScene& scene, const NeedlePlan& p, double t) {
  const Vec3 up(0, 0, 1);
  Vec3 from = scene.needle_home_m();
  t -= p.settle_s;
  if (t < 0.0) return from;
  // straight to the insertion under way (a long run makes thousands)
  const int first = std::min(p.penetrations, static_cast<int>(t / penetration_seconds(p)));
  if (first > 0) {
    from = needle_site(scene, p, first - 1) + p.above_m * up;
    t -= first * penetration_seconds(p);
  }
  for (int i = first; i < p.penetrations; ++i) {
    const Vec3 site = needle_site(scene, p, i);
    const Vec3 start = site + p.above_m * up;
    if (t < p.move_s) return from + smoothstep(t / p.move_s) * (start - from);
    t -= p.move_s;
    const double down = travel_m(p) / p.insert_m_s;
    if (t < down) return start - p.insert_m_s * t * up;
    t -= down;
    if (t < p.hold_s) return site - p.depth_m * up;
    t -= p.hold_s;
    const double back = travel_m(p) / p.withdraw_m_s;
    if (t < back) return site - p.depth_m * up + p.withdraw_m_s * t * up;
    t -= back;
    from = start;
  }
  return from;
}

}  // namespace

double needle_plan_seconds(const NeedlePlan& p) {
  return 2.0 * p.settle_s + p.penetrations * penetration_seconds(p);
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
    const Vec3 tip = plan_tip(scene, plan, t - start->t0);
    return devices::HandPose(scene.hand_for_target(tip), scene.master_home_orientation());
  };
}

}  // namespace falconry::scenes
