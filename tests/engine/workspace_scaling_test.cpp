#include "engine/workspace_scaling.hpp"

#include <gtest/gtest.h>

#include <random>

#include "devices/composite/dual_falcon.hpp"
#include "devices/falcon/falcon_model.hpp"

namespace falconry::engine {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;

Quaterniond random_rotation(std::mt19937& rng, double max_angle) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> a(0.0, max_angle);
  return Quaterniond(AngleAxisd(a(rng), Vec3(n(rng), n(rng), n(rng)).normalized()));
}

double angle_between(const Quaterniond& a, const Quaterniond& b) { return a.angularDistance(b); }

TEST(RotationScaling, KOneIsTheIdentity) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Quaterniond home = random_rotation(rng, M_PI);
    RotationScaling s({RotationScalingParams::Law::constant, 1.0}, home);
    const Quaterniond q = random_rotation(rng, M_PI);
    EXPECT_LT(angle_between(s.scale(q), q), 1e-12);
  }
}

TEST(RotationScaling, RelativeAngleIsMultipliedAboutTheSameAxis) {
  std::mt19937 rng(2);
  for (double k : {2.0, 0.5, 3.0}) {
    for (int i = 0; i < 200; ++i) {
      const Quaterniond home = random_rotation(rng, M_PI);
      RotationScaling s({RotationScalingParams::Law::constant, k}, home);
      const AngleAxisd rel(random_rotation(rng, 0.9 * M_PI / std::max(1.0, k)));
      const Quaterniond q = Quaterniond(rel) * home;
      const AngleAxisd out(s.scale(q) * home.conjugate());
      EXPECT_NEAR(out.angle(), k * rel.angle(), 1e-9);
      EXPECT_LT((out.axis() - rel.axis()).norm(), 1e-9);
    }
  }
}

TEST(RotationScaling, RehomingDoesNotJump) {
  std::mt19937 rng(3);
  RotationScaling s({RotationScalingParams::Law::constant, 2.0}, Quaterniond::Identity());
  const Quaterniond q1 = random_rotation(rng, 0.5);
  const Quaterniond before = s.scale(q1);
  s.rehome(q1);
  EXPECT_LT(angle_between(s.scale(q1), before), 1e-12) << "the clutch keeps the output";
  // after the clutch a further motion is amplified from there
  const Quaterniond d(AngleAxisd(0.1, Vec3::UnitY()));
  const AngleAxisd step(s.scale(d * q1) * before.conjugate());
  EXPECT_NEAR(step.angle(), 0.2, 1e-9);
  EXPECT_LT((step.axis() - Vec3::UnitY()).norm(), 1e-9);
}

TEST(RotationScaling, NonlinearGainGrowsWithTheAngle) {
  RotationScalingParams p;
  p.law = RotationScalingParams::Law::nonlinear;
  RotationScaling s(p);
  EXPECT_EQ(s.gain(0.0), 1.0);
  EXPECT_EQ(s.gain(p.threshold_rad), 1.0);
  EXPECT_GT(s.gain(0.3), 1.0);
  EXPECT_GT(s.gain(0.4), s.gain(0.3));
  EXPECT_EQ(s.gain(3.0), p.k_max);
  // the output angle grows monotonically with the input angle
  double last = 0.0;
  for (double a = 0.01; a < 0.9; a += 0.01) {
    const double out = AngleAxisd(s.scale(Quaterniond(AngleAxisd(a, Vec3::UnitX())))).angle();
    EXPECT_GT(out, last);
    last = out;
  }
}

TEST(TranslationScaling, ScalesAndRehomesWithoutAJump) {
  TranslationScaling t(3.0);
  EXPECT_TRUE(t.scale(Vec3(0.01, 0, -0.02)).isApprox(Vec3(0.03, 0, -0.06)));
  const Vec3 before = t.scale(Vec3(0.01, 0.01, 0));
  t.rehome(Vec3(0.01, 0.01, 0));
  EXPECT_TRUE(t.scale(Vec3(0.01, 0.01, 0)).isApprox(before));
  EXPECT_TRUE(t.scale(Vec3(0.02, 0.01, 0)).isApprox(before + Vec3(0.03, 0, 0)));
}

}  // namespace
}  // namespace falconry::engine
