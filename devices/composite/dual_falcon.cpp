#include "devices/composite/dual_falcon.hpp"

#include <algorithm>
#include <cmath>

#include "devices/falcon/falcon_model.hpp"
#include "core/rotation.hpp"

namespace falconry::devices {

DualFalconGeometry seed_dual_falcon_geometry() {
  // The stylus is vertical at home with its middle at the origin: A above, B below,
  // 165.2 mm apart (paper). Falcon 1 sits behind the stylus facing the user;
  // Falcon 2 is rotated 90 deg about z (paper) and sits to its left. Each
  // Falcon's base origin is 401.9 mm from the stylus middle (paper): its
  // workspace centre is 121.5 mm in front of its base, so the horizontal reach
  // of each extension is 401.9 - 121.5 = 280.4 mm (chosen to match).
  DualFalconGeometry g;
  const double half = 0.5 * g.rigid_length_m;
  const double reach = 0.4019 - FalconModel().workspace_centre_m().z();
  g.falcons[0].device_R_falcon = Mat3::Identity();
  g.falcons[0].centre_m = Vec3(-reach, 0.0, 0.0);
  g.falcons[0].extension_m = Vec3(reach, 0.0, half);
  g.falcons[1].device_R_falcon = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  g.falcons[1].centre_m = Vec3(0.0, -reach, 0.0);
  g.falcons[1].extension_m = Vec3(reach, 0.0, -half);
  return g;
}

Vec3 joint_point_m(const FalconMount& mount, const Vec3& falcon_p_m) {
  return mount.device_R_falcon * (falcon_p_m + mount.extension_m) + mount.centre_m;
}

Vec3 home_axis(const DualFalconGeometry& g) {
  return (joint_point_m(g.falcons[0], Vec3::Zero()) - joint_point_m(g.falcons[1], Vec3::Zero())).normalized();
}

StylusPose stylus_pose(const DualFalconGeometry& g, const Vec3& falcon1_p_m, const Vec3& falcon2_p_m) {
  StylusPose pose;
  pose.joint_a_m = joint_point_m(g.falcons[0], falcon1_p_m);
  pose.joint_b_m = joint_point_m(g.falcons[1], falcon2_p_m);
  const Vec3 ab = pose.joint_a_m - pose.joint_b_m;
  pose.link_length_m = ab.norm();
  pose.length_drift_m = pose.link_length_m - g.rigid_length_m;
  // seed 000 section 3, with the slope normalised (errata)
  pose.axis = ab / pose.link_length_m;
  pose.handle_m = pose.joint_b_m + g.handle_ratio * ab;
  pose.orientation = rotation_between<double>(home_axis(g), pose.axis);
  return pose;
}

std::array<Vec3, 2> grips_for_pose(const DualFalconGeometry& g, const Vec3& handle_m,
                                   const Eigen::Quaterniond& orientation) {
  // a = h + (1 - l) L u and b = h - l L u along the turned home axis, then
  // back through each mount: p = R^T (joint - centre) - extension
  const Vec3 u = orientation * home_axis(g);
  const double L = g.rigid_length_m, l = g.handle_ratio;
  const std::array<Vec3, 2> joints{Vec3(handle_m + (1.0 - l) * L * u), Vec3(handle_m - l * L * u)};
  std::array<Vec3, 2> grips;
  for (std::size_t i = 0; i < 2; ++i) {
    const FalconMount& m = g.falcons[i];
    grips[i] = m.device_R_falcon.transpose() * (joints[i] - m.centre_m) - m.extension_m;
  }
  return grips;
}

Wrench grip_forces_at_handle(const DualFalconGeometry& g, const StylusPose& pose,
                             const std::array<Vec3, 2>& falcon_forces_N) {
  Wrench w;
  const std::array<Vec3, 2> joints{pose.joint_a_m, pose.joint_b_m};
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec3 f = g.falcons[i].device_R_falcon * falcon_forces_N[i];
    w.force_N += f;
    w.torque_Nm += (joints[i] - pose.handle_m).cross(f);
  }
  return w;
}

StylusWrench distribute_wrench(const DualFalconGeometry& g, const StylusPose& pose, const Vec3& force_N,
                               const Vec3& torque_Nm) {
  // With a - h = (1 - l) L u and b - h = -l L u the torque balance reads
  // L u x G = tau_perp for G = (1 - l) F_a - l F_b, and F_a + F_b = F gives
  // F_a = l F + G, F_b = (1 - l) F - G. G's part across u is fixed,
  // G_perp = (tau_perp x u) / L; its part along u is free, and the minimum of
  // |F_a|^2 + |F_b|^2 puts it at (1 - 2 l)/2 (F.u): each joint takes half the
  // force along the stylus, so nothing squeezes it.
  const double l = g.handle_ratio;
  const double L = pose.link_length_m;
  const Vec3& u = pose.axis;
  StylusWrench w;
  w.unrendered_roll_Nm = torque_Nm.dot(u);
  const Vec3 tau_perp = torque_Nm - w.unrendered_roll_Nm * u;
  const Vec3 G = tau_perp.cross(u) / L + 0.5 * (1.0 - 2.0 * l) * force_N.dot(u) * u;
  w.joint_forces_N[0] = l * force_N + G;
  w.joint_forces_N[1] = (1.0 - l) * force_N - G;
  for (int i = 0; i < 2; ++i) {
    w.falcon_forces_N[i] = g.falcons[i].device_R_falcon.transpose() * w.joint_forces_N[i];
  }
  return w;
}

DualMotorCommands dual_motor_commands(const std::array<Mat3, 2>& dx_dtheta, const std::array<Vec3, 2>& falcon_forces_N) {
  DualMotorCommands out;
  std::array<Vec3, 2> tau;
  for (int i = 0; i < 2; ++i) {
    tau[i] = joint_torques_Nm(dx_dtheta[i], device_vector_to_mechanism(falcon_forces_N[i]));
    out.scale = std::min(out.scale, motor_commands(tau[i]).scale);
  }
  for (int i = 0; i < 2; ++i) {
    out.torques_Nm[i] = out.scale * tau[i];
    out.falcons[i] = motor_commands(out.torques_Nm[i]);
    out.falcons[i].saturated = out.scale < 1.0;
    out.falcons[i].scale = out.scale;
  }
  return out;
}

}  // namespace falconry::devices
