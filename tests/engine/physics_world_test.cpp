#include "engine/physics_world.hpp"

#include <gtest/gtest.h>

namespace falconry::engine {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;

constexpr double kStep_s = 1e-3;
constexpr double kGravity = 9.81;

// p x m g about the plate's top centre, the figure of seed 001 eq. (18)
Vec3 weight_moment(const Vec3& r, double m) { return r.cross(Vec3(0, 0, -m * kGravity)); }

TEST(PhysicsWorld, ABallAtRestOnTheLevelPlatePressesWithItsWeightAtItsOffset) {
  PhysicsWorld w;
  const double m = 0.05, radius = 0.02;
  const int plate = w.add_box(Vec3(0.15, 0.15, 0.005), 0.0, BodyPose{Vec3(0, 0, -0.005)}, BodyKind::kinematic);
  const Vec3 p(0.06, -0.04, radius);
  const int ball = w.add_sphere(radius, m, BodyPose{p}, BodyKind::dynamic);
  for (int k = 0; k < 500; ++k) w.step(kStep_s);
  const Vec3 at = w.pose(ball).position_m;
  EXPECT_LT((at - p).norm(), 1e-3) << "at rest where it was put";
  const Wrench c = w.contact_wrench(plate, ball, Vec3::Zero());
  const Vec3 expected_force(0, 0, -m * kGravity);
  EXPECT_LT((c.force_N - expected_force).norm(), 0.02 * m * kGravity) << c.force_N.transpose();
  const Vec3 expected_torque = weight_moment(Vec3(at.x(), at.y(), 0), m);
  EXPECT_LT((c.torque_Nm - expected_torque).norm(), 0.02 * expected_torque.norm()) << c.torque_Nm.transpose();
  // the other way round: the plate pushes the ball up
  EXPECT_LT((w.contact_wrench(ball, plate, Vec3::Zero()).force_N + expected_force).norm(), 0.02 * m * kGravity);
  EXPECT_TRUE(w.in_contact(plate, ball));
}

// A ball put 2 mm into the plate, with gravity off, pushed back out by the
// contact's error reduction: how long (simulated) until half of it is gone
double half_out_s(double dt_s) {
  PhysicsWorld w(Vec3::Zero());
  const double radius = 0.02, into = 0.002;
  w.add_box(Vec3(0.15, 0.15, 0.005), 0.0, BodyPose{Vec3(0, 0, -0.005)}, BodyKind::kinematic);
  const int ball = w.add_sphere(radius, 0.05, BodyPose{Vec3(0, 0, radius - into)}, BodyKind::dynamic);
  for (int k = 1; k * dt_s < 0.1; ++k) {
    w.step(dt_s);
    if (radius - w.pose(ball).position_m.z() < 0.5 * into) return k * dt_s;
  }
  return 1.0;
}

TEST(PhysicsWorld, AContactTakesAPenetrationOutOverTheSameTimeAtEveryRate) {
  // a fixed error reduction per step took it out four times as fast at 4 kHz as at 1 kHz
  const double at_1k = half_out_s(1e-3);
  EXPECT_LT(at_1k, 0.02) << "it comes out within a few correction times";
  for (const double rate : {500.0, 2000.0, 4000.0}) {
    SCOPED_TRACE(rate);
    EXPECT_NEAR(half_out_s(1.0 / rate), at_1k, 0.25 * at_1k + 1.0 / rate);
  }
}

TEST(PhysicsWorld, ABoxHeldByFrictionOnTheTiltedPlateGivesPTimesMg) {
  PhysicsWorld w;
  const double m = 0.2;
  const Quaterniond tilt(AngleAxisd(10.0 * M_PI / 180.0, Vec3::UnitX()));
  Material grippy;
  grippy.friction = 1.0;
  const int plate = w.add_box(Vec3(0.15, 0.15, 0.005), 0.0, BodyPose{tilt * Vec3(0, 0, -0.005), tilt},
                              BodyKind::kinematic, grippy);
  const Vec3 offset_on_plate(0.05, 0.03, 0.02);
  const int box = w.add_box(Vec3(0.02, 0.02, 0.02), m, BodyPose{tilt * offset_on_plate, tilt}, BodyKind::dynamic, grippy);
  for (int k = 0; k < 1000; ++k) w.step(kStep_s);
  EXPECT_LT(w.linear_velocity(box).norm(), 1e-3) << "friction holds it";
  const Vec3 com = w.pose(box).position_m;
  const Wrench c = w.contact_wrench(plate, box, Vec3::Zero());
  const Vec3 expected_torque = weight_moment(com, m);
  EXPECT_LT((c.force_N - Vec3(0, 0, -m * kGravity)).norm(), 0.02 * m * kGravity) << c.force_N.transpose();
  EXPECT_LT((c.torque_Nm - expected_torque).norm(), 0.02 * expected_torque.norm())
      << c.torque_Nm.transpose() << " vs " << expected_torque.transpose();
}

TEST(PhysicsWorld, ABallRollsTowardTheLoweredEdgeOfAKinematicPlate) {
  PhysicsWorld w;
  Material rolling;
  rolling.friction = 0.8;
  const int plate = w.add_box(Vec3(0.2, 0.2, 0.005), 0.0, BodyPose{Vec3(0, 0, -0.005)}, BodyKind::kinematic, rolling);
  const int ball = w.add_sphere(0.02, 0.05, BodyPose{Vec3(0, 0, 0.02)}, BodyKind::dynamic, rolling);
  // lower the +x edge: rotate about y by +5 degrees, gradually, as a hand would
  for (int k = 0; k < 1000; ++k) {
    const double a = 5.0 * M_PI / 180.0 * std::min(1.0, k / 200.0);
    const Quaterniond q(AngleAxisd(a, Vec3::UnitY()));
    w.set_kinematic_pose(plate, BodyPose{q * Vec3(0, 0, -0.005), q});
    w.step(kStep_s);
  }
  EXPECT_GT(w.pose(ball).position_m.x(), 0.02);
  EXPECT_GT(w.linear_velocity(ball).x(), 0.0);
}

TEST(PhysicsWorld, AResetBodyIsPlacedAtRest) {
  PhysicsWorld w;
  w.add_box(Vec3(0.1, 0.1, 0.005), 0.0, BodyPose{Vec3(0, 0, -0.005)}, BodyKind::fixed);
  const int ball = w.add_sphere(0.02, 0.05, BodyPose{Vec3(0, 0, 0.3)}, BodyKind::dynamic);
  for (int k = 0; k < 100; ++k) w.step(kStep_s);
  ASSERT_LT(w.linear_velocity(ball).z(), -0.5) << "falling";
  w.reset_body(ball, BodyPose{Vec3(0.05, 0.0, 0.3)});
  EXPECT_TRUE(w.pose(ball).position_m.isApprox(Vec3(0.05, 0.0, 0.3)));
  EXPECT_EQ(w.linear_velocity(ball), Vec3::Zero());
  w.step(kStep_s);
  EXPECT_NEAR(w.linear_velocity(ball).z(), -9.81 * kStep_s, 1e-6) << "and falls again from rest";
}

TEST(PhysicsWorld, NoContactNoWrench) {
  PhysicsWorld w;
  const int plate = w.add_box(Vec3(0.1, 0.1, 0.005), 0.0, BodyPose{}, BodyKind::fixed);
  const int ball = w.add_sphere(0.02, 0.05, BodyPose{Vec3(0, 0, 0.5)}, BodyKind::dynamic);
  w.step(kStep_s);
  EXPECT_EQ(w.contact_wrench(plate, ball, Vec3::Zero()).force_N, Vec3::Zero());
  EXPECT_FALSE(w.in_contact(plate, ball));
}

}  // namespace
}  // namespace falconry::engine
