#include "core/rotation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace falconry {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;

TEST(Rotation, LogAndExpAreInverse) {
  for (const Vec3& v : {Vec3(0.1, -0.2, 0.3), Vec3(1e-14, 0, 0), Vec3(0, 3.0, 0)}) {
    EXPECT_LT((rotation_log(rotation_exp(v)) - v).norm(), 1e-12);
  }
  // the shorter way round
  EXPECT_NEAR(rotation_log(Quaterniond(AngleAxisd(1.5 * M_PI, Vec3::UnitX()))).x(), -0.5 * M_PI, 1e-12);
}

TEST(Rotation, RotationBetweenTurnsOneDirectionOntoAnotherTheShortestWay) {
  std::srand(7);
  for (int i = 0; i < 500; ++i) {
    const Vec3 a = Vec3::Random().normalized() * (0.5 + i % 3), b = Vec3::Random().normalized();
    const Eigen::Quaterniond q = rotation_between(a, b);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((q * a.normalized() - b).norm(), 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(q).angle(), std::acos(std::clamp(a.normalized().dot(b), -1.0, 1.0)), 1e-9)
        << "no more turn than the angle between them";
  }
  for (const Vec3& a : {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0.3, -0.4, 0.5).normalized()}) {
    const Eigen::Quaterniond q = rotation_between(a, Vec3(-a));
    EXPECT_LT((q * a + a).norm(), 1e-12) << "opposite directions: half a turn";
    EXPECT_LT((rotation_between(a, a).coeffs() - Eigen::Quaterniond::Identity().coeffs()).norm(), 1e-12);
  }
  const Eigen::Quaternionf f = rotation_between<float>(Eigen::Vector3f::UnitZ(), Eigen::Vector3f(0, 1, 0));
  EXPECT_LT((f * Eigen::Vector3f::UnitZ() - Eigen::Vector3f(0, 1, 0)).norm(), 1e-6f);
}

}  // namespace
}  // namespace falconry
