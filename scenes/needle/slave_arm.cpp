#include "scenes/needle/slave_arm.hpp"

#include <algorithm>
#include <cmath>

namespace falconry::scenes {

namespace {

using Eigen::AngleAxisd;

Mat3 rx(double a) { return AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 ry(double a) { return AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 rz(double a) { return AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// the forearm's frame: x along the forearm, y along the shoulder axis
Mat3 arm_rotation(const Joints6& q) { return rz(q[0]) * ry(-(q[1] + q[2])); }

// the wrist: roll about the forearm, bend about y, roll about the tool axis
Mat3 wrist_rotation(const Joints6& q) { return rx(q[3]) * ry(q[4]) * rx(q[5]); }

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

bool within(const SlaveArmGeometry& g, Joints6& q) {
  for (std::size_t i = 0; i < 6; ++i) {
    // a turn either way may bring a roll joint into range
    double best = q[i];
    for (double k : {0.0, -2.0 * M_PI, 2.0 * M_PI}) {
      const double v = q[i] + k;
      if (v >= g.min_rad[i] && v <= g.max_rad[i]) {
        best = v;
        break;
      }
    }
    if (best < g.min_rad[i] || best > g.max_rad[i]) return false;
    q[i] = best;
  }
  return true;
}

}  // namespace

Vec3 slave_wrist_centre(const SlaveArmGeometry& g, const Joints6& q) {
  const Mat3 r1 = rz(q[0]);
  const Vec3 shoulder = Vec3(0, 0, g.base_height_m) + r1 * Vec3(0, g.shoulder_offset_m, 0);
  const Vec3 upper = r1 * Vec3(std::cos(q[1]), 0, std::sin(q[1]));
  const Vec3 fore = r1 * Vec3(std::cos(q[1] + q[2]), 0, std::sin(q[1] + q[2]));
  return shoulder + g.upper_arm_m * upper + g.forearm_m * fore;
}

ArmLinks slave_links(const SlaveArmGeometry& g, const Joints6& q) {
  const Mat3 r1 = rz(q[0]);
  const Vec3 shoulder = Vec3(0, 0, g.base_height_m) + r1 * Vec3(0, g.shoulder_offset_m, 0);
  const Mat3 upper = r1 * ry(-q[1]);
  const Mat3 fore = arm_rotation(q);
  const Mat3 tool = fore * wrist_rotation(q);
  const Vec3 elbow = shoulder + g.upper_arm_m * upper.col(0);
  const Vec3 wrist = elbow + g.forearm_m * fore.col(0);
  ArmLinks l;
  l.shoulder = ArmPose(shoulder, Eigen::Quaterniond(r1));
  l.elbow = ArmPose(elbow, Eigen::Quaterniond(upper));
  l.wrist = ArmPose(wrist, Eigen::Quaterniond(fore));
  l.flange = ArmPose(wrist + g.wrist_to_flange_m * tool.col(0), Eigen::Quaterniond(tool));
  return l;
}

ArmPose slave_forward(const SlaveArmGeometry& g, const Joints6& q) {
  const Mat3 r = arm_rotation(q) * wrist_rotation(q);
  const Vec3 tip = slave_wrist_centre(g, q) + (g.wrist_to_flange_m + g.tool_m) * r.col(0);
  return ArmPose(tip, Eigen::Quaterniond(r));
}

std::optional<Joints6> slave_inverse(const SlaveArmGeometry& g, const ArmPose& target, const Joints6& current) {
  const Mat3 r = target.orientation.normalized().toRotationMatrix();
  // 1. the wrist centre, back along the approach
  const Vec3 w = target.position_m - (g.wrist_to_flange_m + g.tool_m) * r.col(0);
  const double d = g.shoulder_offset_m;
  const double rho2 = w.x() * w.x() + w.y() * w.y() - d * d;
  if (rho2 < 0.0) return std::nullopt;  // inside the shoulder's offset circle
  const double rho = std::sqrt(rho2);
  std::optional<Joints6> best;
  double best_step = 1e9;
  for (int arm = 0; arm < 2; ++arm) {
    // the arm plane's reach: forward (+rho) or over the top (-rho)
    const double reach = arm == 0 ? rho : -rho;
    const double q1 = std::atan2(w.y(), w.x()) - std::atan2(d, reach);
    // 2. shoulder and elbow in the arm's plane
    const double s = w.z() - g.base_height_m;
    const double c3 = (reach * reach + s * s - g.upper_arm_m * g.upper_arm_m - g.forearm_m * g.forearm_m) /
                      (2.0 * g.upper_arm_m * g.forearm_m);
    if (c3 < -1.0 - 1e-12 || c3 > 1.0 + 1e-12) continue;  // out of reach
    for (int elbow = 0; elbow < 2; ++elbow) {
      const double s3 = (elbow == 0 ? 1.0 : -1.0) * std::sqrt(std::max(0.0, 1.0 - c3 * c3));
      const double q3 = std::atan2(s3, std::clamp(c3, -1.0, 1.0));
      const double q2 =
          std::atan2(s, reach) - std::atan2(g.forearm_m * s3, g.upper_arm_m + g.forearm_m * c3);
      Joints6 q{q1, q2, q3, 0, 0, 0};
      // 3. the wrist: what is left of the orientation, as x-y-x angles
      const Mat3 w36 = arm_rotation(q).transpose() * r;
      for (int flip = 0; flip < 2; ++flip) {
        const double sb = std::hypot(w36(0, 1), w36(0, 2)) * (flip == 0 ? 1.0 : -1.0);
        q[4] = std::atan2(sb, w36(0, 0));
        if (std::abs(sb) > 1e-9) {
          q[3] = std::atan2(w36(1, 0) / sb, -w36(2, 0) / sb);
          q[5] = std::atan2(w36(0, 1) / sb, w36(0, 2) / sb);
        } else {
          // bend 0: the rolls add up (or subtract, at a half turn); split evenly
          const double sum = std::atan2(w36(2, 1), w36(1, 1));
          q[3] = q[5] = 0.5 * sum;
        }
        Joints6 candidate = q;
        for (double& a : candidate) a = wrap(a);
        if (!within(g, candidate)) continue;
        double step = 0.0;
        for (std::size_t i = 0; i < 6; ++i) step = std::max(step, std::abs(wrap(candidate[i] - current[i])));
        if (step < best_step) {
          best_step = step;
          best = candidate;
        }
      }
    }
  }
  return best;
}

}  // namespace falconry::scenes
