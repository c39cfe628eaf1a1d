#include "app/device_config.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "app/toml_reader.hpp"

namespace falconry::app {

using namespace falconry::devices;

Status load_dual_falcon(const std::filesystem::path& path, DualFalconGeometry& geometry,
                        engine::SphericalConstraint* constraint) {
  TomlReader r(path);
  DualFalconGeometry g = geometry;
  engine::SphericalConstraint c = constraint ? *constraint : engine::SphericalConstraint{};
  std::array<Vec3, 2> rpy_deg{};
  for (int i = 0; i < 2; ++i) {
    const Vec3 ypr = g.falcons[i].device_R_falcon.eulerAngles(2, 1, 0) * 180.0 / M_PI;
    rpy_deg[i] = Vec3(ypr[2], ypr[1], ypr[0]);
  }
  bool ok = r.vec3("constraint.centre_m", c.centre_m, -1.0, 1.0) &&
            r.number("constraint.radius_m", c.radius_m, 0.0, 1.0) &&
            r.number("constraint.stiffness_N_m", c.stiffness_N_m, 0.0, 10000.0) &&
            r.number("handle_ratio", g.handle_ratio, 0.0, 1.0) &&
            r.number("rigid_length_m", g.rigid_length_m, 0.01, 1.0);
  for (int i = 0; i < 2 && ok; ++i) {
    const std::string s = "falcon" + std::to_string(i + 1) + ".";
    ok = r.vec3(s + "rotation_rpy_deg", rpy_deg[i], -360.0, 360.0) && r.vec3(s + "centre_m", g.falcons[i].centre_m, -2.0, 2.0) &&
         r.vec3(s + "extension_m", g.falcons[i].extension_m, -1.0, 1.0);
    constexpr double deg = M_PI / 180.0;
    // roll about x, then pitch about y, then yaw about z
    g.falcons[i].device_R_falcon = (Eigen::AngleAxisd(rpy_deg[i].z() * deg, Vec3::UnitZ()) *
                                    Eigen::AngleAxisd(rpy_deg[i].y() * deg, Vec3::UnitY()) *
                                    Eigen::AngleAxisd(rpy_deg[i].x() * deg, Vec3::UnitX()))
                                       .toRotationMatrix();
  }
  if (!ok || !r.only_asked()) return r.status();
  geometry = g;
  if (constraint) *constraint = c;
  return Status::ok();
}

Status load_falcon_wrist(const std::filesystem::path& path, WristParams& params) {
  TomlReader r(path);
  WristParams p = params;
  const bool ok =
      r.number("offset_z_m", p.offset_z_m, -0.5, 0.5) && r.number("motor.gear_ratio", p.gear_ratio, 1.0, 1000.0) &&
      r.number("motor.gear_efficiency", p.gear_efficiency, 0.05, 1.0) &&
      r.number("motor.torque_constant_Nm_A", p.torque_constant_Nm_A, 1e-4, 10.0) &&
      r.number("motor.max_current_A", p.max_current_A, 0.01, 30.0) &&
      r.number("motor.counts_per_motor_rev", p.counts_per_motor_rev, 1.0, 1e7) &&
      r.vec3("joints.min_rad", p.joint_min_rad, -M_PI, M_PI) && r.vec3("joints.max_rad", p.joint_max_rad, -M_PI, M_PI) &&
      r.vec3("joints.home_rad", p.home_rad, -M_PI, M_PI) && r.only_asked();
  if (!ok) return r.status();
  if (p.counts_per_motor_rev != std::floor(p.counts_per_motor_rev)) {
    return Status::error("configuration '" + path.string() + "': motor.counts_per_motor_rev must be a whole number (got " +
                         shortest(p.counts_per_motor_rev) + ")");
  }
  if (!(p.joint_min_rad.array() < p.joint_max_rad.array()).all()) {
    return Status::error("configuration '" + path.string() + "': joints.min_rad must be below joints.max_rad");
  }
  if (!(p.home_rad.array() > p.joint_min_rad.array()).all() || !(p.home_rad.array() < p.joint_max_rad.array()).all()) {
    return Status::error("configuration '" + path.string() + "': joints.home_rad must lie within the joints' travel");
  }
  params = p;
  return Status::ok();
}

std::filesystem::path asset_path(const std::filesystem::path& relative) {
  return std::filesystem::path(FALCONRY_ASSET_DIR) / relative;
}

}  // namespace falconry::app
