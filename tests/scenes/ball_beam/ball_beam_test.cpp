// The ball-and-beam scene on its own (no device): Bullet's contact torque
// against eq. (21), which way the ball rolls, rounds, what the hand feels, and
// a frame that shows the ball on the plate.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/render/offscreen.hpp"
#include "engine/render/renderer.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "tests/support/haptic_step.hpp"

namespace falconry::scenes {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;

using falconry::testing::kDt;

// a plate held firmly (a stiff coupling), so a test's tilt is the plate's
BallBeamConfig held_firmly() {
  BallBeamConfig c;
  c.coupling_Nm_rad = 200.0;
  c.coupling_Nm_s_rad = 1.2;
  return c;
}

void settle(BallBeamScene& s, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) s.step_world(kDt);
}

devices::DeviceSample held(const Quaterniond& q) {
  devices::DeviceSample d;
  d.valid = true;
  d.orientation = q;
  return d;
}

TEST(BallBeam, ContactTorqueAgreesWithEquation21ForABallAtRest) {
  for (const Vec3& offset : {Vec3(0.08, -0.05, 0.0), Vec3(-0.12, 0.0, 0.0), Vec3(0.0, 0.15, 0.0)}) {
    BallBeamScene s(held_firmly());
    s.set_plate(Quaterniond::Identity());
    s.new_ball(offset);
    settle(s, 1.0);
    const Vec3 contact = s.contact_torque_Nm(), analytic = s.analytic_torque_Nm();
    ASSERT_GT(analytic.norm(), 0.005);
    EXPECT_LT((contact - analytic).norm(), 0.02 * analytic.norm()) << "contact " << contact.transpose()
                                                                    << " analytic " << analytic.transpose();
    EXPECT_EQ(analytic.z(), 0.0) << "eq. (21) has no vertical part";
    // m g times the lever, with the sign of p x (-m g z)
    const double mg = s.config().ball_mass_kg * 9.81;
    EXPECT_NEAR(analytic.x(), -offset.y() * mg, 0.02 * mg * offset.norm());
    EXPECT_NEAR(analytic.y(), offset.x() * mg, 0.02 * mg * offset.norm());
    EXPECT_LT(s.ball_velocity_m_s().norm(), 5e-3) << "(nearly) at rest on the (nearly) level plate";
  }
}

TEST(BallBeam, TheBallRollsTowardTheLoweredEdge) {
  BallBeamScene s(held_firmly());
  s.set_plate(Quaterniond::Identity());
  s.new_ball();
  settle(s, 0.2);
  s.set_plate(Quaterniond(AngleAxisd(0.08, Vec3::UnitY())));  // lowers the +x edge
  settle(s, 0.6);
  const Vec3 p = s.ball_on_plate_m();
  // a rolling ball: 5/7 g sin(tilt), so about 0.1 m in 0.6 s
  EXPECT_NEAR(p.x(), 0.5 * 5.0 / 7.0 * 9.81 * std::sin(0.08) * 0.36, 0.02);
  EXPECT_NEAR(p.y(), 0.0, 1e-3);
  s.set_plate(Quaterniond(AngleAxisd(0.08, Vec3::UnitX())));  // lowers the -y edge
  const double y0 = s.ball_on_plate_m().y();
  settle(s, 0.3);
  EXPECT_LT(s.ball_on_plate_m().y(), y0 - 0.005);
}

TEST(BallBeam, AFallenBallEndsTheRoundAndTheNextWaitsForALevelPlate) {
  BallBeamScene s;
  s.attach(6);
  engine::HapticSnapshot snap;
  double t = 0.0;
  const Quaterniond tilted(AngleAxisd(0.25, Vec3::UnitY()));
  for (int i = 0; i < 1000; ++i) (void)s.tick(held(tilted), t += kDt, kDt);
  EXPECT_TRUE(s.ball_waiting()) << "no ball drops on a tilted plate";
  for (int i = 0; i < 1000; ++i) (void)s.tick(held(Quaterniond::Identity()), t += kDt, kDt);
  ASSERT_FALSE(s.ball_waiting()) << "the plate is level: the ball dropped";
  EXPECT_LT(s.ball_on_plate_m().head<2>().norm(), 1e-3) << "at the centre";
  for (int i = 0; i < 4000 && s.rounds() == 0; ++i) (void)s.tick(held(tilted), t += kDt, kDt);
  ASSERT_EQ(s.rounds(), 1) << "the ball rolled off the lowered edge";
  s.annotate(snap);
  const BallBeamView view = engine::read_view<BallBeamView>(snap);
  EXPECT_EQ(view.falls, 1);
  EXPECT_GT(view.last_round_s, 0.3) << "the round lasted while the ball rolled";
  EXPECT_TRUE(view.waiting) << "the next ball waits";
  EXPECT_EQ(view.balance_s, 0.0);
  EXPECT_NE(s.overlay(snap).find("falls 1"), std::string::npos);
  EXPECT_NE(s.overlay(snap).find("re-level"), std::string::npos) << s.overlay(snap);
  // swinging through level does not drop it: level for 0.3 s does
  for (int i = 0; i < 20; ++i) (void)s.tick(held(Quaterniond::Identity()), t += kDt, kDt);
  for (int i = 0; i < 500; ++i) (void)s.tick(held(tilted), t += kDt, kDt);
  EXPECT_TRUE(s.ball_waiting());
  for (int i = 0; i < 1000; ++i) (void)s.tick(held(Quaterniond::Identity()), t += kDt, kDt);
  EXPECT_FALSE(s.ball_waiting());
  EXPECT_EQ(s.rounds(), 1);
}

TEST(BallBeam, TheHandFeelsKTimesTheBallsTorqueAndNothingAboutTheVertical) {
  BallBeamConfig c = held_firmly();
  c.centring_Nm_rad = 0.0;
  c.centring_Nm_s_rad = 0.0;
  c.mode = 1;
  c.rotation_k = 2.0;  // seed 000's scaling: by virtual work the hand feels k times the torque
  BallBeamScene s(c);
  s.attach(6);
  s.new_ball(Vec3(0.1, 0.0, 0.0));
  double t = 0.0;
  Wrench w;
  for (int i = 0; i < 300; ++i) w = s.tick(held(Quaterniond::Identity()), t += kDt, kDt);
  const Vec3 tau = s.analytic_torque_Nm();
  ASSERT_GT(tau.norm(), 0.05);
  // (the display's 40 Hz filter lags the ball a little as it starts to roll)
  EXPECT_LT((w.torque_Nm - c.rotation_k * tau).norm(), 0.01 * c.rotation_k * tau.norm());
  EXPECT_EQ(w.torque_Nm.z(), 0.0);
  EXPECT_EQ(w.force_N, Vec3::Zero());
  // a single Falcon: the same torque through the lever, as a force
  BallBeamScene lever(c);
  lever.attach(3);
  lever.new_ball(Vec3(0.1, 0.0, 0.0));
  devices::DeviceSample d;
  d.valid = true;
  t = 0.0;
  for (int i = 0; i < 300; ++i) w = lever.tick(d, t += kDt, kDt);
  const Vec3 tl = lever.analytic_torque_Nm();
  EXPECT_NEAR(w.force_N.x(), tl.y() / c.lever_m, 0.01 * tl.norm() / c.lever_m);
  EXPECT_NEAR(w.force_N.y(), -tl.x() / c.lever_m, 0.01 * tl.norm() / c.lever_m);
  EXPECT_EQ(w.torque_Nm, Vec3::Zero());
}

TEST(BallBeam, ThePlateIsLevelAtTheDevicesLevelAndButtonOneReHomesItWhereTheHandIs) {
  BallBeamConfig c = held_firmly();
  c.rotation_k = 2.0;
  BallBeamScene s(c);
  s.attach(6);
  double t = 0.0;
  const Quaterniond leaning(AngleAxisd(0.1, Vec3::UnitX()));
  // the first sample is not home: the device's own level is
  for (int i = 0; i < 200; ++i) (void)s.tick(held(leaning), t += kDt, kDt);
  // k = 2: the plate leans twice as far
  EXPECT_NEAR(Eigen::AngleAxisd(s.plate_orientation()).angle(), 0.2, 0.01);
  devices::DeviceSample press = held(leaning);
  press.buttons = 1;
  for (int i = 0; i < 200; ++i) (void)s.tick(press, t += kDt, kDt);
  EXPECT_LT(Eigen::AngleAxisd(s.plate_orientation()).angle(), 0.01) << "level again, the hand where it was";
  // held down, the button does not re-home again: tilting from here tilts the plate
  press.orientation = Quaterniond(AngleAxisd(0.15, Vec3::UnitX()));
  for (int i = 0; i < 200; ++i) (void)s.tick(press, t += kDt, kDt);
  EXPECT_NEAR(Eigen::AngleAxisd(s.plate_orientation()).angle(), 0.1, 0.01);
}

// a single Falcon's lever re-levels too: button 1 makes the grip's place the
// level one (it re-levelled only an orientation, and a one-Falcon player
// whose ball fell off a tilted plate was stuck)
TEST(BallBeam, ButtonOneReLevelsASingleFalconsLeverWhereTheGripIs) {
  BallBeamScene s(held_firmly());
  s.attach(3);
  double t = 0.0;
  devices::DeviceSample d;
  d.valid = true;
  d.position_m = Vec3(0.01, 0.0, 0.0);  // 1 cm toward the user: 0.1 rad through the 10 cm lever
  for (int i = 0; i < 300; ++i) (void)s.tick(d, t += kDt, kDt);
  EXPECT_NEAR(Eigen::AngleAxisd(s.plate_orientation()).angle(), 0.01 / s.config().lever_m, 0.005);
  EXPECT_TRUE(s.ball_waiting());
  d.buttons = 1;
  for (int i = 0; i < 600; ++i) (void)s.tick(d, t += kDt, kDt);
  EXPECT_LT(Eigen::AngleAxisd(s.plate_orientation()).angle(), 0.005) << "level with the grip where it is";
  EXPECT_FALSE(s.ball_waiting()) << "and the ball dropped";
}

TEST(BallBeam, SwingTakesOutOnlyTheTwistAboutTheVertical) {
  const Quaterniond tilt(AngleAxisd(0.3, Vec3(1, 1, 0).normalized()));
  const Quaterniond q = tilt * Quaterniond(AngleAxisd(0.7, Vec3::UnitZ()));
  const Quaterniond sw = swing_of(q);
  EXPECT_LT(sw.angularDistance(tilt), 1e-9);
  EXPECT_NEAR((sw * Vec3::UnitZ()).dot(q * Vec3::UnitZ()), 1.0, 1e-12) << "the plate's normal is kept";
}

TEST(BallBeam, AFrameShowsTheBallOnThePlate) {
  std::string error;
  auto context = engine::OffscreenContext::create(640, 480, error);
  ASSERT_TRUE(context) << error;
  engine::Renderer renderer;
  ASSERT_TRUE(renderer.init(error)) << error;
  BallBeamScene s;
  s.set_plate(Quaterniond(AngleAxisd(0.05, Vec3::UnitX())));
  s.new_ball(Vec3(0.06, -0.05, 0.0));
  settle(s, 0.05);
  engine::HapticSnapshot snap;
  s.annotate(snap);
  engine::DrawList frame;
  s.draw(snap, frame);
  engine::OrbitCamera camera;
  s.home_camera(camera);
  const engine::RenderView view = engine::render_view(camera.view(), 640, 480);
  renderer.render(frame, view, 640, 480);
  const Image im = context->read();
  auto rgb = [&](const Vec3& p) {
    const auto px = engine::project_to_pixel(view.projection * view.view, p.cast<float>(), 640, 480);
    if (!px || px->x() < 0 || px->y() < 0 || px->x() >= 640 || px->y() >= 480) {
      ADD_FAILURE() << "off the frame: " << p.transpose();
      return std::array<int, 3>{0, 0, 0};
    }
    const int x = static_cast<int>(px->x()), y = static_cast<int>(px->y());
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * 640 + static_cast<std::size_t>(x));
    return std::array<int, 3>{im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
  };
  const Vec3 ball = body_position(engine::read_view<BallBeamView>(snap).ball);
  const auto red = rgb(ball + Vec3(0, 0, 0.5 * s.config().ball_radius_m));
  EXPECT_GT(red[0], red[1] + 80) << "the ball is red where it projects";
  EXPECT_GT(red[0], red[2] + 80);
  // the plate beside it: wood (red > green > blue, bright)
  const Vec3 on_plate = Vec3(0, 0, s.config().plate_height_m + s.config().plate_half_thickness_m) +
                        s.plate_orientation() * Vec3(-0.1, 0.1, 0.0);
  const auto wood = rgb(on_plate);
  EXPECT_GT(wood[0], wood[2] + 40);
  EXPECT_GT(wood[1], wood[2] + 10);
  EXPECT_GT(wood[0] + wood[1] + wood[2], 300);
}

}  // namespace
}  // namespace falconry::scenes
