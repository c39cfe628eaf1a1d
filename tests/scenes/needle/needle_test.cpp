// The needle-insertion teleoperation scene, driven tick by tick with a master
// pose: what the master feels in either scheme, the torque of an inserted
// needle pushed sideways or twisted, the slave's hold on an unreachable
// target, a scheme switch without a step, and the frame's dimpling skin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Geometry>

#include "engine/render/mesh.hpp"
#include "scenes/needle/needle.hpp"
#include "tests/support/haptic_step.hpp"

namespace falconry::scenes {
namespace {

using falconry::testing::kDt;
using Eigen::Quaterniond;

struct Master {
  Vec3 p = Vec3::Zero();
  Quaterniond q = Quaterniond::Identity();
  Vec3 v = Vec3::Zero();
};

// the master held still at the origin until the scene has taken its home there
void hold_still(NeedleScene& scene, double& t) {
  for (int i = 0; i < 1000 && !scene.homed(); ++i) {
    devices::DeviceSample s;
    s.valid = true;
    (void)scene.tick(s, t, kDt);
    t += kDt;
  }
  ASSERT_TRUE(scene.homed());
}

// ticks the scene for `seconds` with the master moving as `at` says; `each` sees every tick's output
void run(NeedleScene& scene, double& t, double seconds, const std::function<Master(double)>& at,
         const std::function<void(const Wrench&)>& each = {}) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) {
    const Master m = at(t);
    devices::DeviceSample s;
    s.valid = true;
    s.position_m = m.p;
    s.velocity_m_s = m.v;
    s.orientation = m.q;
    const Wrench w = scene.tick(s, t, kDt);
    if (each) each(w);
    t += kDt;
  }
}

// the master going down at 6 mm/s from its home to `depth` below it, then holding
std::function<Master(double)> press(double depth, double from_t = 0.0) {
  return [depth, from_t](double t) {
    Master m;
    const double d = std::min(depth, 0.006 * (t - from_t));
    m.p = Vec3(0, 0, -std::max(0.0, d));
    if (d > 0.0 && d < depth) m.v = Vec3(0, 0, -0.006);
    return m;
  };
}

NeedleConfig quiet(TeleoperationScheme scheme = TeleoperationScheme::kUncoupled) {
  NeedleConfig c;
  c.scheme = scheme;
  c.sensor_noise_N = 0.0;
  c.sensor_noise_Nm = 0.0;
  return c;
}

TEST(Needle, TheArmHoldsTheNeedleOverThePhantomPointingDown) {
  NeedleScene scene(quiet());
  double t = 0;
  hold_still(scene, t);  // the scene takes its home
  run(scene, t, 0.5, [](double) { return Master{}; });
  EXPECT_FALSE(scene.slave_fault());
  EXPECT_LT((scene.slave_tool().position_m - scene.needle_home_m()).norm(), 1e-6);
  EXPECT_NEAR((scene.slave_tool().orientation * Vec3::UnitX()).z(), -1.0, 1e-9);
  EXPECT_FALSE(scene.tissue_force().in_contact);
}

TEST(Needle, UncoupledTheMasterDisplaysTheSensorsForceAndTheSlaveYieldsByFOverK) {
  NeedleScene scene(quiet());
  double t = 0;
  hold_still(scene, t);  // the scene takes its home
  Wrench last;
  // 18 mm down: 8 mm past the skin, which the slave's admittance gives way to
  run(scene, t, 4.0, press(0.018), [&](const Wrench& w) { last = w; });
  ASSERT_TRUE(scene.tissue_force().in_contact);
  ASSERT_GT(scene.tissue_force().dimple_m, 0.0) << "the skin is pushed in, not yet punctured";
  const Vec3 f = scene.sensor().force_N;
  EXPECT_GT(f.z(), 0.3) << "the skin pushes the needle back up";
  EXPECT_LT((last.force_N - f).norm(), 1e-12) << "uncoupled: the master shows the sensor's force (gain 1)";
  // the admittance's offset from the master, at rest, is F/K (Table 1: K = 160 N/m)
  const double offset = scene.admittance().position_m().z() - scene.master_target().position_m.z();
  EXPECT_NEAR(offset, f.z() / 160.0, 0.02 * f.z() / 160.0 + 5e-5);
}

TEST(Needle, CoupledTheMasterFeelsMinusTheSlavesCouplingForce) {
  const NeedleConfig c = quiet(TeleoperationScheme::kCoupled);
  NeedleScene scene(c);
  const double Kc = c.coupling.stiffness.force, Bc = c.coupling.damping.force;
  double t = 0, largest = 0.0, worst = 0.0;
  hold_still(scene, t);  // the scene takes its home
  const auto at = press(0.015);
  for (int i = 0; i < 3000; ++i, t += kDt) {
    // the slave as the tick finds it (its coupling uses the measured tip)
    const Vec3 x_s = scene.slave_tool().position_m, v_s = scene.slave_velocity_m_s();
    const Master m = at(t);
    devices::DeviceSample s;
    s.valid = true;
    s.position_m = m.p;
    s.velocity_m_s = m.v;
    const Wrench w = scene.tick(s, t, kDt);
    // seed 000: F_master = K_c x_e + B_c v_e on x_e = x_m - x_s, pulling the two together
    const Vec3 expected = -(Kc * (scene.master_target().position_m - x_s) + Bc * (scene.master_velocity_m_s() - v_s));
    worst = std::max(worst, (w.force_N - expected).norm());
    EXPECT_LT((w.force_N + scene.coupling_wrench().slave_force_N).norm(), 1e-12) << "F_slave = -F_master";
    largest = std::max(largest, w.force_N.norm());
  }
  EXPECT_LT(worst, 1e-9) << "the hand feels the coupling's spring and damper";
  EXPECT_GT(largest, 0.2) << "and the skin's push reaches the hand through the coupling";
  // the master is below the slave the skin holds back
  EXPECT_LT(scene.coupling_wrench().slave_force_N.z(), 0.0) << "the coupling pulls the slave down, toward the master";
  EXPECT_GT(scene.coupling_wrench().master_force_N.z(), 0.0) << "and the master up, toward the slave";
  // at rest the admittance's input is the sensor's force plus -F_master: its offset is their sum over K
  const double offset = scene.admittance().position_m().z() - scene.master_target().position_m.z();
  const double input = scene.sensor().force_N.z() + scene.coupling_wrench().slave_force_N.z();
  EXPECT_GT(scene.sensor().force_N.z(), 0.3);
  EXPECT_NEAR(offset, input / 160.0, 0.02 * std::abs(input) / 160.0 + 2e-5);
}

TEST(Needle, AnInsertedNeedlePushedSidewaysOrTwistedGivesTheDeviceATorque) {
  for (int twist = 0; twist < 2; ++twist) {
    NeedleScene scene(quiet());
    scene.attach(5);
    double t = 0;
    hold_still(scene, t);  // the scene takes its home
    run(scene, t, 7.0, press(0.035));
    ASSERT_EQ(scene.tissue_force().layer, 1) << "the tip is in the wax";
    ASSERT_GT(scene.tissue_force().depth_m, 0.015);
    Wrench w;
    run(
        scene, t, 1.0,
        [twist](double) {
          Master m;
          m.p = Vec3(0, twist ? 0.0 : 0.003, -0.035);
          if (twist) m.q = Quaterniond(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
          return m;
        },
        [&](const Wrench& x) { w = x; });
    if (twist) {
      // the needle turned about +x (k = 2: 0.2 rad) about its tip; the shaft in the wax resists it
      EXPECT_LT(w.torque_Nm.x(), -1e-3) << "twist: the torque turns it back";
    } else {
      // the shaft moved +y is pulled back -y along its length, above the tip: a torque about +x
      EXPECT_GT(w.torque_Nm.x(), 1e-3) << "lateral push";
      EXPECT_LT(w.force_N.y(), -0.05) << "and a force back toward the path";
    }
    EXPECT_LT(std::abs(w.torque_Nm.z()), 0.2 * std::abs(w.torque_Nm.x())) << "about the needle's own axis: little";
  }
}

TEST(Needle, AnUnreachableTargetHoldsTheArmRaisesAFaultAndTheArmTakesUpTheMasterAgain) {
  NeedleScene scene(quiet());
  double t = 0;
  hold_still(scene, t);  // the scene takes its home
  run(scene, t, 0.2, [](double) { return Master{}; });
  // the master lifted at 10 cm/s to 60 cm: the arm's reach ends well before
  bool faulted = false;
  Joints6 held{};
  double largest_during = 0.0;
  const double t0 = t;
  run(
      scene, t, 6.5,
      [t0](double now) {
        Master m;
        m.p = Vec3(0, 0, std::min(0.6, 0.1 * (now - t0)));
        return m;
      },
      [&](const Wrench& w) {
        if (!faulted && scene.slave_fault()) {
          faulted = true;
          held = scene.joints();
        }
        if (scene.slave_fault()) largest_during = std::max(largest_during, w.force_N.norm() + w.torque_Nm.norm());
      });
  ASSERT_TRUE(faulted);
  EXPECT_GT(scene.slave_tool().position_m.z(), 0.3) << "it went as far as it could";
  EXPECT_EQ(scene.faults(), engine::kFaultSlave);
  {
    engine::HapticSnapshot snap;
    scene.annotate(snap);
    snap.faults = scene.faults();
    EXPECT_NE(scene.overlay(snap).find("SLAVE HOLDING"), std::string::npos) << "the operator is told";
  }
  EXPECT_EQ(largest_during, 0.0) << "a fault: no force on the hand, on any tick of it";
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(scene.joints()[i], held[i], 1e-3) << "joint " << i << " holds";
  // the master brought back to where the arm holds: it follows again
  const Vec3 hand = scene.hand_for_target(scene.slave_tool().position_m);
  run(scene, t, 0.1, [hand](double) { Master m; m.p = hand; return m; });
  EXPECT_FALSE(scene.slave_fault());
  EXPECT_EQ(scene.faults(), 0u);
  const Vec3 before = scene.slave_tool().position_m;
  run(scene, t, 1.0, [hand](double) { Master m; m.p = hand - Vec3(0, 0, 0.02); return m; });
  EXPECT_NEAR(scene.slave_tool().position_m.z(), before.z() - 0.02, 1e-3) << "the arm tracks the master again";
}

// a hand still settling (an emulated one blending in after homing) does not
// set the home: the scene waits until the master is held still, displaying
// nothing, and takes its home where it came to rest
TEST(Needle, TheHomeIsTakenWhereTheMasterComesToRest) {
  NeedleScene scene(quiet());
  double t = 0;
  const Vec3 rest(0.004, -0.007, 0.002);
  run(scene, t, 0.3, [&](double now) {
    Master m;
    m.v = Vec3(0.0, 0.03, 0.0);
    m.p = rest + m.v * (now - 0.3);
    return m;
  }, [](const Wrench& w) { EXPECT_EQ(w.force_N, Vec3::Zero()) << "nothing displayed before the home"; });
  EXPECT_FALSE(scene.homed()) << "moving at 30 mm/s";
  run(scene, t, 0.3, [&](double) { Master m; m.p = rest; return m; });
  ASSERT_TRUE(scene.homed()) << "still for 0.2 s";
  EXPECT_LT((scene.master_target().position_m - scene.needle_home_m()).norm(), 1e-9)
      << "the hand where it came to rest commands the needle's home";
}

TEST(Needle, AfterAFaultButtonOneClutchesTheMasterToWhereTheArmHolds) {
  NeedleScene scene(quiet());
  double t = 0;
  hold_still(scene, t);  // the scene takes its home
  // a jump far out of reach: the arm, held to its joints' speed, lags and stops where it was
  run(scene, t, 1.0, [](double now) { Master m; m.p = Vec3(0, 0, now > 0.1 ? 0.6 : 0.0); return m; });
  ASSERT_TRUE(scene.slave_fault());
  const Vec3 held = scene.slave_tool().position_m;
  run(scene, t, 0.05, [](double) { Master m; m.p = Vec3(0, 0, 0.6); m.q = Quaterniond::Identity(); return m; });
  ASSERT_TRUE(scene.slave_fault()) << "the master is far from the arm";
  devices::DeviceSample s;
  s.valid = true;
  s.position_m = Vec3(0, 0, 0.6);
  s.buttons = 1;
  (void)scene.tick(s, t, kDt);
  EXPECT_FALSE(scene.slave_fault());
  EXPECT_LT((scene.master_target().position_m - held).norm(), 1e-9) << "the master now commands the held pose";
  run(scene, t, 1.0, [](double) { Master m; m.p = Vec3(0, 0, 0.59); return m; });
  EXPECT_FALSE(scene.slave_fault());
  EXPECT_NEAR(scene.slave_tool().position_m.z(), held.z() - 0.01, 1e-3) << "and the arm follows it from there";
}

TEST(Needle, SwitchingSchemeWhileRunningBlendsWithoutAStep) {
  // the master moving down through the air: uncoupled it feels nothing, coupled
  // the admittance's lag behind it (B v / (K + Kc)) through Kc
  auto biggest_step = [](double switch_s) {
    NeedleConfig c = quiet();
    c.switch_s = switch_s;
    NeedleScene scene(c);
    double t = 0;
    hold_still(scene, t);  // the scene takes its home
    run(scene, t, 0.6, press(0.01));
    ParamValues v = scene.values();
    EXPECT_EQ(scene.params()[0].key, "teleoperation.scheme");
    v[0] = 1.0;  // coupled
    scene.apply(v);
    double step = 0.0;
    Vec3 last = Vec3::Zero();
    run(scene, t, 0.6, press(0.01), [&](const Wrench& w) {
      step = std::max(step, (w.force_N - last).norm());
      last = w.force_N;
    });
    EXPECT_EQ(scene.coupling_blend(), 1.0);
    EXPECT_GT(last.z(), 0.05) << "coupled: the hand is held back";
    return step;
  };
  const double abrupt = biggest_step(0.0), blended = biggest_step(0.5);
  EXPECT_GT(abrupt, 0.05);
  EXPECT_LT(blended, 0.05 * abrupt) << "over half a second, no step the hand would feel";
}

TEST(Needle, TheSensorIsNoisyButFiltered) {
  NeedleConfig c;  // 0.01 N of noise, a 50 Hz filter
  NeedleScene scene(c);
  double t = 0, sum = 0, sum2 = 0;
  hold_still(scene, t);  // the scene takes its home
  int n = 0;
  run(scene, t, 2.0, [](double) { return Master{}; }, [&](const Wrench&) {
    const double f = scene.sensor().force_N.x();
    sum += f;
    sum2 += f * f;
    ++n;
  });
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 0.002);
  EXPECT_GT(sd, 0.001) << "noise is there";
  EXPECT_LT(sd, 0.006) << "a 50 Hz low-pass at 1 kHz passes about a sixth of white noise's variance";
}

TEST(Needle, TheFrameShowsTheSkinDimpledUnderTheNeedleAndAHoleAfter) {
  NeedleScene scene(quiet());
  double t = 0;
  hold_still(scene, t);  // the scene takes its home
  run(scene, t, 4.0, press(0.018));
  engine::HapticSnapshot s;
  scene.annotate(s);
  const double dimple = engine::read_view<NeedleView>(s).dimple_m;
  ASSERT_GT(dimple, 0.001);
  engine::DrawList frame;
  scene.draw(s, frame);
  ASSERT_EQ(frame.surfaces.size(), 1u);
  float lowest = 0.0f;
  for (const engine::MeshVertex& v : frame.surfaces[0]->vertices) lowest = std::min(lowest, v.position.z());
  EXPECT_NEAR(lowest, -dimple, 0.35 * dimple) << "the dimple's depth, within the grid's spacing";
  EXPECT_EQ(engine::read_view<NeedleView>(s).holes, 0u);
  // on through the skin and out again: one hole
  run(scene, t, 4.0, press(0.035, 1.0));
  run(scene, t, 3.0, [](double) { return Master{}; });
  scene.annotate(s);
  EXPECT_EQ(scene.phantom().holes().size(), 1u);
  const NeedleView after = engine::read_view<NeedleView>(s);
  EXPECT_EQ(after.holes, 1u);
  EXPECT_EQ(after.dimple_m, 0.0) << "out of the phantom: no dimple";
}

}  // namespace
}  // namespace falconry::scenes
