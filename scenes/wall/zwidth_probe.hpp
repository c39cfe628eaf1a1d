// The Z-width probe: the virtual wall of wall_scene at one stiffness K and
// damping B after another, each touched the same way, and what the contact did
// measured on the haptic thread (Colgate and Brown 1994 measured the range of
// K and B a device renders stably; this is that measurement, on the device the
// loop drives).
//
// The wall is a floor here (its normal up, +z of the device frame), so that
// the grip's own weight holds it in contact when nothing else does. Each
// trial: the probe lifts the tool to a point above the floor on a gentle
// spring and damper, holds it there, lets go, and renders the wall alone
// while the tool falls onto it and rests (or bounces, or buzzes). A holding
// hand, where there is one, aims at the lift point, then presses into the
// floor. What is judged is the last part of each contact, once the impact has
// had time to die out.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "devices/emulation/operator_hand.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_kind.hpp"
#include "scenes/wall/virtual_wall.hpp"

namespace falconry::scenes {

struct ZWidthPoint {
  double stiffness_N_m = 0.0;
  double damping_N_s_m = 0.0;
};

// chosen: a contact long enough that a stable one has rung down well before
// its judged part (the emulated Falcon, 0.13 kg and b = 0.35 N s/m along z,
// rings down by e in 0.7 s), and two judged windows to tell a ring that dies
// from one that lasts; a grid of a hundred points is about five minutes of
// simulated time, a few seconds of wall time
struct ZWidthSchedule {
  double floor_m = -0.02;        // the floor's height, device frame z
  double lift_m = 0.015;         // the hold point, above the floor
  double lead_s = 1.0;           // before the first trial: the force ramps in, the tool is lifted
  double lift_s = 0.5;           // each trial: lifted and held
  double contact_s = 2.5;        // then the wall alone
  double judged_s = 0.5;         // the contact's last part, judged, and the part before it, compared
  double press_m = 0.005;        // a holding hand's aim below the floor while in contact
  double hold_stiffness_N_m = 150.0;   // the lift's spring and damper (stable on every device)
  double hold_damping_N_s_m = 3.0;
  double hold_Nm_rad = 0.3;            // and the stylus' orientation held level throughout
  double hold_Nm_s_rad = 0.005;
  double trial_s() const { return lift_s + contact_s; }
};

// what one trial's contact did
struct ZWidthTrial {
  bool touched = false;          // the tool reached the floor
  double amplitude_m = 0.0;      // the tool's height, peak to peak, over the judged part
  double earlier_amplitude_m = 0.0;  // and over the part before it
  double mean_penetration_m = 0.0;  // over the judged part
  int contact_losses = 0;        // the tool left the floor after first touching it
  int judged_losses = 0;         // of which in the judged part
  double generated_J = 0.0;      // the largest fall of the port's dissipated energy within the contact
  double taken_J = 0.0;          // the most the port had taken in since the contact began (the observer's count)
  double peak_force_N = 0.0;
  std::uint32_t limited_ticks = 0;  // the wrench was cut to the force limit
  std::uint32_t judged_limited_ticks = 0;  // of which in the judged part
};

// where the probe is: which trial, and whether it lifts or touches
struct ZWidthView {
  int trial = -1;     // -1: the lead; == points: done
  bool contact = false;
  double penetration_m = 0.0;
  double floor_m = 0.0;
};

class ZWidthProbe final : public Scene {
 public:
  ZWidthProbe(std::vector<ZWidthPoint> points, const ZWidthSchedule& schedule = {});
  static constexpr const char* kName = "zwidth";
  std::string name() const override { return kName; }
  std::string title() const override { return "Z-width probe"; }
  const std::vector<ParamSpec>& params() const override;
  ParamValues values() const override { return {}; }
  void apply(const ParamValues&) override {}
  Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) override;
  // the trial's measures are taken here, from the tick's final snapshot
  // (the rendered force after the guard, the observer's energy)
  void annotate(engine::HapticSnapshot& snapshot) const override;
  double stored_energy_J() const override { return stored_J_; }
  void draw(const engine::HapticSnapshot& snapshot, engine::DrawList& frame) const override;
  void home_camera(engine::OrbitCamera& camera) const override;

  // the whole sweep's length, from the first tick
  double duration_s() const;
  // the hand's aim now (haptic thread: the emulators ask during the device's read)
  devices::HandPose hand_aim() const;
  // after the loop has stopped
  const std::vector<ZWidthTrial>& trials() const { return trials_; }
  // how many trials ran their whole contact (all of them, unless a signal ended the run)
  std::size_t completed_trials() const;
  const std::vector<ZWidthPoint>& points() const { return points_; }
  const ZWidthSchedule& schedule() const { return schedule_; }

 private:
  std::vector<ZWidthPoint> points_;
  ZWidthSchedule schedule_;
  VirtualWallParams wall_;
  int trial_ = -1;
  bool contact_ = false;
  double penetration_m_ = 0.0;
  double stored_J_ = 0.0;
  std::atomic<bool> pressing_{false};  // read by the hand, on the same thread: atomic for the window's reads
  // the trial being measured (haptic thread)
  mutable std::vector<ZWidthTrial> trials_;
  mutable int measuring_ = -1;
  mutable double most_dissipated_J_ = 0.0;
  mutable double energy_at_start_J_ = 0.0;
  mutable double judged_low_m_ = 0.0, judged_high_m_ = 0.0, judged_sum_m_ = 0.0;
  mutable double earlier_low_m_ = 0.0, earlier_high_m_ = 0.0;
  mutable long judged_ticks_ = 0, earlier_ticks_ = 0;
  mutable bool in_contact_ = false;
  double judged_from_s_ = 0.0;  // within the trial's contact
  double contact_t_s_ = 0.0;    // time into this trial's contact
  double last_t_s_ = -1.0;      // the last tick's
};

// the probe as a kind the session can open (it is not in the registry: the
// demo builds it with its grid)
SceneKind zwidth_kind(std::vector<ZWidthPoint> points, const ZWidthSchedule& schedule = {});

}  // namespace falconry::scenes
