#include "engine/passivity_observer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace falconry::engine {
namespace {

const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();
constexpr double kT = 1e-3;

// A one-dimensional port driven along x by a prescribed motion, rendering
// `law(x_now, x_before)` each tick and holding it until the next; returns
// the observer's energy after every tick.
template <class Law>
std::vector<double> drive(const std::vector<double>& x, Law law) {
  PassivityObserver o;
  std::vector<double> energy;
  for (std::size_t k = 0; k < x.size(); ++k) {
    o.observe(Vec3(x[k], 0, 0), kLevel);
    const double before = k ? x[k - 1] : x[k];
    const double before2 = k > 1 ? x[k - 2] : before;
    o.sent(Vec3(law(x[k], before, before2), 0, 0), Vec3::Zero());
    energy.push_back(o.energy().total_J());
  }
  return energy;
}

std::vector<double> sine(double amplitude_m, double hz, double seconds) {
  std::vector<double> x;
  for (int k = 0; k * kT < seconds; ++k) x.push_back(amplitude_m * std::sin(2 * std::numbers::pi * hz * k * kT));
  return x;
}

TEST(PassivityObserver, AHeldSpringShowsTheEnergyItsZeroOrderHoldAdds) {
  // F(k) = -K x(k) held over the next step adds exactly K/2 of every squared
  // step: after whole periods (back at x = 0) the count is -K/2 sum(dx^2)
  constexpr double K = 2000.0;
  const std::vector<double> x = sine(0.005, 5.0, 1.0);
  const std::vector<double> e = drive(x, [](double now, double, double) { return -K * now; });
  double steps = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) steps += (x[k] - x[k - 1]) * (x[k] - x[k - 1]);
  const double stored_end = 0.5 * K * x.back() * x.back();
  EXPECT_NEAR(e.back(), stored_end - 0.5 * K * steps, 1e-12);
  EXPECT_LT(e.back(), 0.0) << "a sampled spring alone is active";
}

TEST(PassivityObserver, ASpringWithEnoughDampingStaysPassive) {
  // Colgate and Schenkel: passive when the damping is over K T / 2 (here B =
  // 2 N s/m against K T / 2 = 1): the count never falls below zero, at any
  // speed, and grows with every cycle
  constexpr double K = 2000.0, B = 2.0;
  for (double hz : {0.5, 5.0, 40.0}) {
    const std::vector<double> e =
        drive(sine(0.004, hz, 1.0), [](double now, double before, double) { return -K * now - B * (now - before) / kT; });
    EXPECT_GE(*std::min_element(e.begin(), e.end()), 0.0) << hz << " Hz";
    EXPECT_GT(e.back(), 0.0) << hz << " Hz";
  }
}

TEST(PassivityObserver, ASpringOneTickLateWithNegativeDampingGoesNegative) {
  constexpr double K = 2000.0, B = -1.0;
  const std::vector<double> e = drive(
      sine(0.004, 5.0, 1.0), [](double, double before, double before2) { return -K * before - B * (before - before2) / kT; });
  EXPECT_LT(e.back(), -1e-3) << "an active element generates energy";
  // and it keeps generating: the count is lower after each whole period
  EXPECT_LT(e[999], e[599]);
  EXPECT_LT(e[599], e[199]);
}

TEST(PassivityObserver, CountsRotationOnItsOwnChannel) {
  // a torsion spring about z, one tick late: rotation's count goes negative,
  // translation's stays zero
  constexpr double K = 2.0;
  PassivityObserver o;
  double angle_before = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double angle = 0.3 * std::sin(2 * std::numbers::pi * 4.0 * k * kT);
    o.observe(Vec3::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(angle, Vec3::UnitZ())));
    o.sent(Vec3::Zero(), Vec3(0, 0, -K * angle_before));
    angle_before = angle;
  }
  EXPECT_LT(o.energy().rotation_J, -1e-4);
  EXPECT_EQ(o.energy().translation_J, 0.0);
}

TEST(PassivityObserver, AFaultStartsANewCountOfMotionWithoutLosingTheEnergy) {
  PassivityObserver o;
  o.observe(Vec3(0, 0, 0), kLevel);
  o.sent(Vec3(-1, 0, 0), Vec3::Zero());
  o.observe(Vec3(0.01, 0, 0), kLevel);  // moved 10 mm against 1 N: the hand did 10 mJ
  EXPECT_NEAR(o.energy().translation_J, 0.01, 1e-15);
  o.sent(Vec3::Zero(), Vec3::Zero());
  o.lose_pose();
  o.observe(Vec3(0.5, 0, 0), kLevel);  // a jump through the fault is no motion under force
  EXPECT_NEAR(o.energy().translation_J, 0.01, 1e-15);
  EXPECT_EQ(o.step_m(), Vec3::Zero());
}

// a mass with a little damping on a stiff wall rendered a tick late: the
// device alone goes unstable; the controller keeps its count at zero and
// stops the oscillation
struct Bounce {
  double peak_late_m = 0.0;   // the largest excursion over the last second
  double lowest_energy_J = 0.0;
};

Bounce bounce(bool controller) {
  constexpr double m = 0.1, b = 0.3, K = 3000.0;
  constexpr int kSub = 20;
  double x = -0.002, v = 0.0, held = 0.0, x_before = x;
  PassivityObserver o;
  Bounce out;
  for (int k = 0; k < 3000; ++k) {
    for (int i = 0; i < kSub; ++i) {
      const double a = (held - b * v) / m;
      v += a * kT / kSub;
      x += v * kT / kSub;
    }
    o.observe(Vec3(x, 0, 0), kLevel);
    double f = -K * x_before;  // the position read a tick ago: the loop's delay
    if (controller) f += passivity_control(o, kT).wrench.force_N.x();
    x_before = x;
    held = f;
    o.sent(Vec3(f, 0, 0), Vec3::Zero());
    out.lowest_energy_J = std::min(out.lowest_energy_J, o.energy().translation_J);
    if (k >= 2000) out.peak_late_m = std::max(out.peak_late_m, std::abs(x));
  }
  return out;
}

TEST(PassivityObserver, CountingFromNowForgetsWhatWasGeneratedAndGoesOnCounting) {
  // a spring held into the wall at 5 mm, after a count that went negative
  PassivityObserver o;
  o.observe(Vec3(0.0, 0, 0), kLevel);
  o.sent(Vec3(5.0, 0, 0), Vec3::Zero());  // pushing the tool out...
  o.observe(Vec3(0.002, 0, 0), kLevel);   // ...as it moves out: 10 mJ generated
  ASSERT_NEAR(o.energy().total_J(), -0.010, 1e-12);
  const double stored = 0.5 * 2000.0 * 0.005 * 0.005;
  o.restart_count(stored);
  EXPECT_EQ(o.energy().total_J(), stored) << "the count less what the spring holds starts at 0";
  EXPECT_EQ(passivity_control(o, kT).damping_N_s_m, 0.0) << "the controller no longer pays back the old deficit";
  // the motion and the held wrench go on: the next step is counted, not lost
  o.sent(Vec3(-10.0, 0, 0), Vec3::Zero());
  o.observe(Vec3(0.003, 0, 0), kLevel);
  EXPECT_NEAR(o.energy().total_J(), stored + 0.010, 1e-12);
}

TEST(PassivityController, DampsWhatTheObserverSaysWasGenerated) {
  const Bounce alone = bounce(false), controlled = bounce(true);
  EXPECT_GT(alone.peak_late_m, 0.004) << "K = 3000 is past this device's 2 b / (3 T) = 200 N/m: it grows";
  EXPECT_LT(alone.lowest_energy_J, -0.01);
  EXPECT_LT(controlled.peak_late_m, 0.2 * 0.002) << "the controller brings it to rest";
  EXPECT_GT(controlled.lowest_energy_J, -2e-3) << "what it lets through is a tick's worth at a time";
}

TEST(PassivityController, PaysWhatWasGeneratedEvenWhileASpringHoldsMore) {
  // 2 mJ generated while a spring holds 5 mJ: the count alone is +3 mJ
  PassivityObserver o;
  o.observe(Vec3(0.0, 0, 0), kLevel);
  o.sent(Vec3(1.0, 0, 0), Vec3::Zero());
  o.observe(Vec3(-0.003, 0, 0), kLevel);  // 3 mJ in: the hand pushed against the force
  ASSERT_NEAR(o.energy().total_J(), 0.003, 1e-12);
  EXPECT_EQ(passivity_control(o, kT).damping_N_s_m, 0.0) << "the count alone says passive";
  const PassivityControl c = passivity_control(o, kT, 0.005);
  EXPECT_GT(c.damping_N_s_m, 0.0) << "less what the spring holds, 2 mJ were generated";
  EXPECT_GT(c.wrench.force_N.x(), 0.0) << "against the motion (the tool moved toward -x)";
}

TEST(PassivityController, DoesNothingWhilePassiveAndIsCapped) {
  PassivityObserver o;
  o.observe(Vec3::Zero(), kLevel);
  o.sent(Vec3(-1, 0, 0), Vec3::Zero());
  o.observe(Vec3(0.001, 0, 0), kLevel);  // +1 mJ in
  EXPECT_EQ(passivity_control(o, kT).damping_N_s_m, 0.0);
  o.sent(Vec3(10, 0, 0), Vec3::Zero());
  o.observe(Vec3(0.002, 0, 0), kLevel);  // 10 mJ out: 9 mJ generated, at 1 m/s
  const PassivityControl c = passivity_control(o, kT);
  EXPECT_NEAR(c.damping_N_s_m, 9.0, 1e-9) << "alpha = 9 mJ / (1 ms (1 m/s)^2)";
  EXPECT_NEAR(c.wrench.force_N.x(), -9.0, 1e-9);
  o.sent(Vec3(1000, 0, 0), Vec3::Zero());
  o.observe(Vec3(0.003, 0, 0), kLevel);
  EXPECT_EQ(passivity_control(o, kT).damping_N_s_m, kMaxControllerDamping_N_s_m);
}

}  // namespace
}  // namespace falconry::engine
