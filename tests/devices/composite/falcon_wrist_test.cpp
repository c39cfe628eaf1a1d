#include "devices/composite/falcon_wrist.hpp"

#include <gtest/gtest.h>

namespace falconry::devices {
namespace {

TEST(FalconWrist, BlockJacobianDecouplesPositionAndOrientation) {
  Mat3 JF;
  JF << 1, 2, 3, 4, 5, 6, 7, 8, 10;
  const Mat3 JW = wrist_jacobian(Vec3(0.1, 0.2, 0.3));
  const Mat6 J = block_jacobian(JF, JW);
  Vec6 rates;
  rates << 0.1, 0.2, 0.3, 0, 0, 0;
  EXPECT_TRUE((J * rates).tail<3>().isZero()) << "the Falcon's joints do not turn the tool";
  rates << 0, 0, 0, 0.3, -0.2, 0.1;
  EXPECT_TRUE((J * rates).head<3>().isZero()) << "the wrist does not move the tool point (d6 = 0)";
  // virtual work through the whole block: tau . q_dot = wrench . twist
  Vec6 wrench;
  wrench << 1, -2, 0.5, 0.1, 0.2, -0.3;
  rates << 0.3, -0.1, 0.2, 0.5, 0.4, -0.2;
  EXPECT_NEAR((J.transpose() * wrench).dot(rates), wrench.dot(J * rates), 1e-12);
}

TEST(FalconWrist, TheDeviceReportsIdentityAtTheWristsHomeAndRotationForUndoesIt) {
  const WristParams p;
  EXPECT_LT((wrist_orientation(p, p.home_rad) - Mat3::Identity()).norm(), 1e-12);
  const Vec3 q(0.2, 0.5, -0.3);
  EXPECT_LT((wrist_rotation_for(p, wrist_orientation(p, q)) - wrist_rotation(q)).norm(), 1e-12);
}

TEST(FalconWrist, TheToolPointIsTheFalconOffsetByTheWristAndBack) {
  WristParams p;
  p.offset_z_m = 0.035;
  const Vec3 grip(0.01, -0.02, 0.03);
  const Vec3 tool = tool_from_falcon_m(p, grip);
  EXPECT_NEAR((tool - grip - Vec3(0.035, 0, 0)).norm(), 0.0, 1e-15) << "of_z along the mechanism's z: the device's x";
  EXPECT_NEAR((falcon_from_tool_m(p, tool) - grip).norm(), 0.0, 1e-15);
  const Vec3 mech(0.0, 0.01, 0.12);
  EXPECT_NEAR((wrist_tool_position_m(p, mech) - Vec3(0.0, 0.01, 0.155)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace falconry::devices
