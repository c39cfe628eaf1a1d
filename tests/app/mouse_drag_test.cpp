// The window's mouse and gamepad as the emulated hand's input: a drag's
// travel and turn at the scene's resolution, and a stick's dead zone and speed.
#include <gtest/gtest.h>

#include <cmath>

#include "app/mouse_drag.hpp"
#include "scenes/ball_beam/ball_beam.hpp"

namespace falconry::app {
namespace {

TEST(MouseDrag, APixelTiltsTheBallAndBeamsPlateATenthOfADegreeOnEveryDevice) {
  scenes::BallBeamScene scene;
  const scenes::MouseMapping m = scene.mouse(scene.values());
  ASSERT_TRUE(m.drag_tilts);
  const ViewAxes view;  // looking along -x: right is +y, up is +z
  // a 5/6-DOF tool turns; the plate turns k times the hand
  devices::HandPose tool;
  left_drag(tool, m, 1.0, true, view, 1.0, 0.0);
  EXPECT_NEAR(Eigen::AngleAxisd(tool.orientation).angle() * scene.config().rotation_k, 0.1 * M_PI / 180.0, 1e-9);
  EXPECT_EQ(tool.position_m, Vec3::Zero()) << "a turning tool's grip stays put";
  // a single Falcon's grip moves, the lever turning it into the same tilt
  devices::HandPose grip;
  left_drag(grip, m, 1.0, false, view, 0.0, -1.0);  // up the screen: away from the viewer
  EXPECT_NEAR(grip.position_m.norm() / scene.config().lever_m, 0.1 * M_PI / 180.0, 1e-9);
  EXPECT_LT(grip.position_m.x(), 0.0) << "away from the viewer, who looks along -x";
  // a right-drag turns about the view's up axis a pixel's angle a pixel, and a push moves away from the viewer
  devices::HandPose turned;
  right_drag(turned, m, 1.0, view, 10.0, 0.0);
  EXPECT_NEAR(Eigen::AngleAxisd(turned.orientation).angle(), 10.0 * m.rad_per_px, 1e-12);
  EXPECT_NEAR(std::abs(Eigen::AngleAxisd(turned.orientation).axis().dot(view.up)), 1.0, 1e-12);
  devices::HandPose pushed;
  push_away(pushed, m, 1.0, view, 16.0);
  EXPECT_NEAR(pushed.position_m.dot(-view.back), 16.0 * m.metres_per_px, 1e-12);
  // the sensitivity scales it
  devices::HandPose fast;
  left_drag(fast, m, 3.0, false, view, 0.0, -1.0);
  EXPECT_NEAR(fast.position_m.norm(), 3.0 * grip.position_m.norm(), 1e-12);
}

TEST(MouseDrag, AStickInsideItsDeadZoneMovesNothingAndFullTiltMovesAtItsSpeed) {
  EXPECT_EQ(stick_drag(0.1, -0.05, 0.016).dx_px, 0.0) << "a resting stick reads a little off zero";
  EXPECT_EQ(stick_drag(0.1, -0.05, 0.016).dy_px, 0.0);
  const StickDrag full = stick_drag(1.0, 0.0, 0.5);
  EXPECT_NEAR(full.dx_px, 0.5 * kStickPixelsPerS, 1e-9);
  EXPECT_EQ(full.dy_px, 0.0);
  const StickDrag half = stick_drag(0.0, -0.575, 1.0);  // halfway past the dead zone
  EXPECT_NEAR(half.dy_px, -0.25 * kStickPixelsPerS, 1e-9) << "the speed grows with the square of the tilt";
  EXPECT_EQ(stick_drag(std::nan(""), 0.0, 0.016).dx_px, 0.0) << "a broken reading moves nothing";
}

// the frame a button goes down in carries the pointer's travel from before
// the press: it does not drag; the next frames do, until it is let go
TEST(MouseDrag, APressDragsFromTheFrameAfterItAndNotBefore) {
  HeldButton b;
  EXPECT_FALSE(b.drags(false));
  EXPECT_FALSE(b.drags(true)) << "the press";
  EXPECT_TRUE(b.drags(true));
  EXPECT_TRUE(b.drags(true));
  EXPECT_FALSE(b.drags(false)) << "let go";
  EXPECT_FALSE(b.drags(true)) << "pressed again: a new press";
}

// an aim past what the device can reach (the stylus' sphere) stays a lead's
// length from the grip: the firm hand pushes under the force limit and its
// aim comes back with the grip, instead of holding the device at the limit
TEST(MouseDrag, TheAimStaysWithinTheHandsReachOfTheGrip) {
  const devices::HandFeel firm = devices::firm_hand();
  const double lead = mouse_lead_m(firm.grip.stiffness_N_m, 1, 8.9);
  EXPECT_LT(firm.grip.stiffness_N_m * lead, 8.9) << "the hand's push at full lead is under the limit";
  EXPECT_NEAR(lead, 0.9 * 8.9 / 1000.0, 1e-12);
  // the stylus is held by its two grips, each as firmly: half the lead (at 8 mm
  // the two pushed 15 N against its sphere, held at the limit)
  const double stylus = mouse_lead_m(firm.grip.stiffness_N_m, 2, 8.9);
  EXPECT_LT(2.0 * firm.grip.stiffness_N_m * stylus, 8.9);
  EXPECT_NEAR(stylus, 0.5 * lead, 1e-12);
  devices::HandPose aim;
  aim.position_m = Vec3(0.05, -0.03, 0.05);  // 60 px too far, past the sphere
  const Vec3 grip(0.01, 0.0, 0.0);
  keep_within_reach(aim, grip, lead);
  EXPECT_NEAR((aim.position_m - grip).norm(), lead, 1e-12);
  EXPECT_GT((aim.position_m - grip).normalized().dot(Vec3(0.04, -0.03, 0.05).normalized()), 0.999)
      << "toward where it aimed";
  // an aim within reach is left where it is
  devices::HandPose near;
  near.position_m = grip + Vec3(0.002, 0.0, 0.0);
  keep_within_reach(near, grip, lead);
  EXPECT_EQ(near.position_m, grip + Vec3(0.002, 0.0, 0.0));
}

}  // namespace
}  // namespace falconry::app
