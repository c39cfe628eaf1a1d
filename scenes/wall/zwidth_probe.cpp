#include "scenes/wall/zwidth_probe.hpp"

#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"
#include "scenes/scene_kind.hpp"

namespace falconry::scenes {

using engine::Colour;
using engine::Primitive;
using engine::Vec3f;

ZWidthProbe::ZWidthProbe(std::vector<ZWidthPoint> points, const ZWidthSchedule& schedule)
    : points_(std::move(points)), schedule_(schedule), trials_(points_.size()) {
  wall_.normal = Vec3::UnitZ();
  wall_.offset_m = schedule_.floor_m;
  judged_from_s_ = schedule_.contact_s - schedule_.judged_s;
}

const std::vector<ParamSpec>& ZWidthProbe::params() const {
  static const std::vector<ParamSpec> none;
  return none;
}

double ZWidthProbe::duration_s() const {
  return schedule_.lead_s + double(points_.size()) * schedule_.trial_s() + schedule_.lift_s;
}

std::size_t ZWidthProbe::completed_trials() const {
  // a trial's contact ends a tick before the next trial's lift begins
  const double done = (last_t_s_ - schedule_.lead_s + 2e-3) / schedule_.trial_s();
  return done <= 0.0 ? 0 : std::min(points_.size(), static_cast<std::size_t>(done));
}

devices::HandPose ZWidthProbe::hand_aim() const {
  const double z = pressing_.load(std::memory_order_relaxed) ? schedule_.floor_m - schedule_.press_m
                                                             : schedule_.floor_m + schedule_.lift_m;
  return devices::HandPose(Vec3(0, 0, z), Eigen::Quaterniond::Identity());
}

Wrench ZWidthProbe::tick(const devices::DeviceSample& s, double t_s, double) {
  const ZWidthSchedule& c = schedule_;
  last_t_s_ = t_s;
  const double since = t_s - c.lead_s;
  const int n = static_cast<int>(points_.size());
  trial_ = since < 0.0 ? -1 : std::min(n, static_cast<int>(since / c.trial_s()));
  const double in_trial = trial_ >= 0 && trial_ < n ? since - trial_ * c.trial_s() : 0.0;
  contact_ = trial_ >= 0 && trial_ < n && in_trial >= c.lift_s;
  contact_t_s_ = contact_ ? in_trial - c.lift_s : 0.0;
  pressing_.store(contact_, std::memory_order_relaxed);

  Wrench w;
  if (contact_) {
    wall_.stiffness_N_m = points_[static_cast<std::size_t>(trial_)].stiffness_N_m;
    wall_.damping_N_s_m = points_[static_cast<std::size_t>(trial_)].damping_N_s_m;
    const WallContact contact = wall_force(wall_, s.position_m, s.velocity_m_s);
    w.force_N = contact.force_N;
    penetration_m_ = contact.penetration_m;
    stored_J_ = contact.stored_energy_J;
  } else {
    // lifted to the hold point on a gentle spring and damper
    const Vec3 hold(0, 0, c.floor_m + c.lift_m);
    w.force_N = c.hold_stiffness_N_m * (hold - s.position_m) - c.hold_damping_N_s_m * s.velocity_m_s;
    penetration_m_ = std::max(0.0, c.floor_m - s.position_m.z());
    stored_J_ = 0.0;
  }
  // the tool's orientation held level (the stylus: nothing else keeps its two
  // grips a stylus when no hand holds them; the wrist: its handle)
  w.torque_Nm = -c.hold_Nm_rad * rotation_log(s.orientation);
  return w;
}

void ZWidthProbe::annotate(engine::HapticSnapshot& s) const {
  engine::write_view(s, ZWidthView{trial_, contact_, penetration_m_, schedule_.floor_m});
  if (!contact_) {
    measuring_ = -1;
    return;
  }
  ZWidthTrial& m = trials_[static_cast<std::size_t>(trial_)];
  const double dissipated = engine::dissipated_energy_J(s);
  if (measuring_ != trial_) {
    measuring_ = trial_;
    most_dissipated_J_ = dissipated;
    energy_at_start_J_ = s.energy_J + s.energy_rotation_J;
    judged_ticks_ = earlier_ticks_ = 0;
    judged_sum_m_ = 0.0;
    in_contact_ = false;
  }
  const bool touching = penetration_m_ > 0.0;
  if (touching) m.touched = true;
  if (in_contact_ && !touching) {
    ++m.contact_losses;
    if (contact_t_s_ >= judged_from_s_) ++m.judged_losses;
  }
  in_contact_ = touching;
  most_dissipated_J_ = std::max(most_dissipated_J_, dissipated);
  m.generated_J = std::max(m.generated_J, most_dissipated_J_ - dissipated);
  m.taken_J = std::max(m.taken_J, s.energy_J + s.energy_rotation_J - energy_at_start_J_);
  m.peak_force_N = std::max(m.peak_force_N, s.force_N.norm());
  if (s.faults & engine::kFaultLimited) {
    ++m.limited_ticks;
    if (contact_t_s_ >= judged_from_s_) ++m.judged_limited_ticks;
  }
  const double z = s.tool_position_m.z();
  if (contact_t_s_ >= judged_from_s_ - schedule_.judged_s && contact_t_s_ < judged_from_s_) {
    if (earlier_ticks_ == 0) earlier_low_m_ = earlier_high_m_ = z;
    earlier_low_m_ = std::min(earlier_low_m_, z);
    earlier_high_m_ = std::max(earlier_high_m_, z);
    ++earlier_ticks_;
    m.earlier_amplitude_m = earlier_high_m_ - earlier_low_m_;
  }
  if (contact_t_s_ >= judged_from_s_) {
    if (judged_ticks_ == 0) judged_low_m_ = judged_high_m_ = z;
    judged_low_m_ = std::min(judged_low_m_, z);
    judged_high_m_ = std::max(judged_high_m_, z);
    judged_sum_m_ += penetration_m_;
    ++judged_ticks_;
    m.amplitude_m = judged_high_m_ - judged_low_m_;
    m.mean_penetration_m = judged_sum_m_ / double(judged_ticks_);
  }
}

void ZWidthProbe::draw(const engine::HapticSnapshot& s, engine::DrawList& d) const {
  using engine::pose_matrix;
  const ZWidthView view = engine::read_view<ZWidthView>(s);
  const Eigen::Quaternionf none = Eigen::Quaternionf::Identity();
  d.bounds_centre = Vec3f(0, 0, static_cast<float>(view.floor_m));
  d.bounds_radius_m = 0.12f;
  const float floor = static_cast<float>(view.floor_m);
  d.add(Primitive::kBox, pose_matrix(Vec3f(0, 0, floor - 0.01f), none, Vec3f(0.12f, 0.12f, 0.02f)),
        view.contact ? Colour(0.35f, 0.55f, 0.85f, 0.8f) : Colour(0.55f, 0.57f, 0.6f, 0.8f));
  const Vec3f p = s.tool_position_m.cast<float>();
  d.add(Primitive::kSphere, pose_matrix(p, none, Vec3f::Constant(0.006f)),
        view.penetration_m > 0.0 ? Colour(0.9f, 0.15f, 0.1f, 1) : Colour(0.95f, 0.65f, 0.15f, 1));
  d.arrow(p, 0.012f * s.force_N.cast<float>(), Colour(0.95f, 0.2f, 0.6f, 1), 0.0015f);
}

void ZWidthProbe::home_camera(engine::OrbitCamera& c) const {
  c.home(Vec3f(0, 0, static_cast<float>(schedule_.floor_m)), 0.3f, 0.75f, 0.3f);
}

namespace {
class ZWidthSettings final : public SceneSettings {
 public:
  ZWidthSettings(std::vector<ZWidthPoint> points, const ZWidthSchedule& schedule)
      : points_(std::move(points)), schedule_(schedule) {}
  const std::vector<ParamSpec>& specs() const override {
    static const std::vector<ParamSpec> none;
    return none;
  }
  double get(std::size_t) const override { return 0.0; }
  void set(std::size_t, double) override {}
  std::string check() const override { return {}; }
  std::unique_ptr<Scene> make() const override { return std::make_unique<ZWidthProbe>(points_, schedule_); }
  std::unique_ptr<SceneSettings> clone() const override { return std::make_unique<ZWidthSettings>(*this); }

 private:
  std::vector<ZWidthPoint> points_;
  ZWidthSchedule schedule_;
};
}  // namespace

SceneKind zwidth_kind(std::vector<ZWidthPoint> points, const ZWidthSchedule& schedule) {
  SceneKind k;
  k.name = ZWidthProbe::kName;
  k.title = "Z-width probe";
  k.summary = "the wall as a floor at one stiffness and damping after another, each touched the same way";
  k.defaults = [points = std::move(points), schedule] { return std::make_unique<ZWidthSettings>(points, schedule); };
  k.player = [](Scene& scene) {
    const auto* probe = static_cast<const ZWidthProbe*>(&scene);
    return devices::PoseTrajectory([probe](double) { return probe->hand_aim(); });
  };
  k.view_fields = {view_column("trial", &ZWidthView::trial), view_column("penetration_m", &ZWidthView::penetration_m)};
  return k;
}

}  // namespace falconry::scenes
