#include "app/scene_config.hpp"

#include <cmath>

#include "app/toml_reader.hpp"
#include "scenes/needle/needle.hpp"

namespace falconry::app {

Status load_ball_beam(const std::filesystem::path& path, scenes::BallBeamConfig& c) {
  TomlReader r(path);
  if (!r.ok()) return r.status();
  scenes::BallBeamConfig v = c;
  r.number("ball.radius_m", v.ball_radius_m, 0.005, 0.1);
  r.number("ball.mass_kg", v.ball_mass_kg, 0.001, 2.0);
  r.number("ball.friction", v.ball_friction, 0.0, 2.0);
  r.number("ball.rolling_friction", v.rolling_friction, 0.0, 0.01);
  r.number("ball.restitution", v.restitution, 0.0, 1.0);
  r.number("plate.half_size_m", v.plate_half_m, 0.05, 1.0);
  r.number("plate.half_thickness_m", v.plate_half_thickness_m, 0.002, 0.05);
  r.number("plate.height_m", v.plate_height_m, 0.3, 2.0);
  r.number("plate.max_tilt_rad", v.max_tilt_rad, 0.05, 1.2);
  r.number("plate.mass_kg", v.plate_mass_kg, 0.01, 20.0);
  r.number("coupling.stiffness_Nm_rad", v.coupling_Nm_rad, 0.01, 100.0);
  r.number("coupling.damping_Nm_s_rad", v.coupling_Nm_s_rad, 0.0, 10.0);
  r.number("room.half_size_m", v.room_half_m, 1.0, 20.0);
  r.number("room.wall_height_m", v.wall_height_m, 0.5, 10.0);
  r.number("device.rotation_k", v.rotation_k, 0.5, 4.0);
  r.number("device.lever_m", v.lever_m, 0.01, 0.5);
  r.number("feel.torque_gain", v.torque_gain, 0.0, 3.0);
  r.number("feel.centring_Nm_rad", v.centring_Nm_rad, 0.0, 0.3);
  r.number("feel.centring_Nm_s_rad", v.centring_Nm_s_rad, 0.0, 0.02);
  std::string mode = v.mode == 1 ? "analytic" : "contact";
  r.string("feel.mode", mode);
  r.only_asked();
  if (!r.ok()) return r.status();
  if (mode != "contact" && mode != "analytic")
    return Status::error(path.string() + ": feel.mode must be \"contact\" or \"analytic\" (got \"" + mode + "\")");
  if (v.plate_height_m - v.plate_half_m * std::sin(v.max_tilt_rad) < 0.1)
    return Status::error(path.string() + ": the plate is too low to tilt that far without touching the floor");
  v.mode = mode == "analytic" ? 1 : 0;
  c = v;
  return Status::ok();
}

namespace {

void read_layer(TomlReader& r, const std::string& name, scenes::TissueLayer& l) {
  auto number = [&](const char* key, double& v, double min, double max) { r.number(name + "." + key, v, min, max); };
  number("thickness_m", l.thickness_m, 0.0005, 0.2);
  number("k1_N_m", l.k1_N_m, 0.0, 1e5);
  number("k2_N_m2", l.k2_N_m2, 0.0, 1e8);
  number("puncture_N", l.puncture_N, 0.0, 20.0);
  number("coulomb_in_N_m", l.coulomb_in_N_m, 0.0, 1e4);
  number("coulomb_out_N_m", l.coulomb_out_N_m, 0.0, 1e4);
  number("viscous_N_s_m2", l.viscous_N_s_m2, 0.0, 1e5);
  number("stick_N_m", l.stick_N_m, 0.0, 1e4);
  number("stick_band_m_s", l.stick_band_m_s, 0.0, 0.1);
  number("cutting_N", l.cutting_N, 0.0, 10.0);
  number("lateral_N_m2", l.lateral_N_m2, 0.0, 1e7);
  number("damping_N_s_m", l.damping_N_s_m, 0.0, 100.0);
}

}  // namespace

Status load_needle(const std::filesystem::path& path, scenes::NeedleConfig& c) {
  TomlReader r(path);
  if (!r.ok()) return r.status();
  scenes::NeedleConfig v = c;
  r.number("phantom.surface_z_m", v.tissue.surface_z_m, 0.005, 0.3);
  r.number("phantom.centre_x_m", v.tissue.centre_m.x(), 0.1, 0.6);
  r.number("phantom.centre_y_m", v.tissue.centre_m.y(), -0.4, 0.4);
  r.number("phantom.half_size_m", v.tissue.half_size_m, 0.01, 0.2);
  r.number("phantom.hole_radius_m", v.tissue.hole_radius_m, 0.0001, 0.01);
  r.number("phantom.home_above_m", v.home_above_m, 0.0, 0.05);
  read_layer(r, "skin", v.tissue.layers[0]);
  read_layer(r, "wax", v.tissue.layers[1]);
  std::string scheme = v.scheme == scenes::TeleoperationScheme::kCoupled ? "coupled" : "uncoupled";
  r.string("teleoperation.scheme", scheme);
  r.number("teleoperation.translation_scale", v.translation_scale, 0.2, 4.0);
  r.number("teleoperation.rotation_k", v.rotation_k, 0.5, 4.0);
  r.number("teleoperation.force_gain", v.force_gain, 0.0, 3.0);
  r.number("teleoperation.torque_gain", v.torque_gain, 0.0, 3.0);
  r.number("teleoperation.switch_s", v.switch_s, 0.0, 5.0);
  // <force, moment> pairs, as in Table 1
  auto pair = [&](const std::string& key, engine::Gains& out, double min, double max) {
    std::vector<double> values;
    if (r.numbers(key, values, 2, min, max) && !values.empty()) out = {values[0], values[1]};
  };
  pair("admittance.stiffness", v.admittance.stiffness, 0.01, 1000.0);
  pair("admittance.damping", v.admittance.damping, 0.0, 200.0);
  pair("coupling.stiffness", v.coupling.stiffness, 0.0, 1000.0);
  pair("coupling.damping", v.coupling.damping, 0.0, 50.0);
  r.number("admittance.mass_kg", v.admittance.mass.force, 0.01, 10.0);
  r.number("admittance.inertia_kg_m2", v.admittance.mass.moment, 1e-4, 1.0);
  r.number("sensor.noise_N", v.sensor_noise_N, 0.0, 0.2);
  r.number("sensor.noise_Nm", v.sensor_noise_Nm, 0.0, 0.01);
  r.number("sensor.cutoff_Hz", v.sensor_cutoff_Hz, 1.0, 400.0);
  r.number("arm.tool_m", v.arm.tool_m, 0.02, 0.3);
  r.number("arm.servo_time_constant_s", v.servo_time_constant_s, 0.0005, 0.1);
  r.number("arm.joint_speed_rad_s", v.joint_speed_rad_s, 0.1, 10.0);
  r.number("arm.reengage_m", v.reengage_m, 0.0005, 0.05);
  r.number("arm.reengage_rad", v.reengage_rad, 0.01, 1.0);
  r.only_asked();
  if (!r.ok()) return r.status();
  if (scheme != "uncoupled" && scheme != "coupled")
    return Status::error(path.string() + ": teleoperation.scheme must be \"uncoupled\" or \"coupled\" (got \"" +
                         scheme + "\")");
  v.scheme = scheme == "coupled" ? scenes::TeleoperationScheme::kCoupled : scenes::TeleoperationScheme::kUncoupled;
  const double bottom = v.tissue.layers[0].thickness_m + v.tissue.layers[1].thickness_m;
  if (v.tissue.surface_z_m < bottom - 1e-12)
    return Status::error(path.string() + ": the phantom's layers (" + std::to_string(bottom) +
                         " m) are thicker than its top is high (phantom.surface_z_m = " +
                         std::to_string(v.tissue.surface_z_m) + " m): it would stand below the table");
  // the arm must reach the needle's home, and the phantom's bottom under its
  // middle and under the corners of the experiment's grid of sites (24 mm out)
  const scenes::NeedleScene probe(v);
  const Vec3 home = probe.needle_home_m();
  const Vec3 down(0, 0, v.home_above_m + bottom);
  const std::pair<const char*, Vec3> targets[] = {
      {"the needle's home over the phantom", home},
      {"the phantom's bottom under its middle", home - down},
      {"the phantom's bottom under a corner site", home - down + Vec3(0.024, 0.024, 0)},
      {"the phantom's bottom under a corner site", home - down + Vec3(0.024, -0.024, 0)},
      {"the phantom's bottom under a corner site", home - down + Vec3(-0.024, 0.024, 0)},
      {"the phantom's bottom under a corner site", home - down + Vec3(-0.024, -0.024, 0)},
  };
  for (const auto& [what, at] : targets) {
    if (probe.joints_for(at)) continue;
    return Status::error(path.string() + ": the arm cannot reach " + what + " (" + std::to_string(at.x()) + ", " +
                         std::to_string(at.y()) + ", " + std::to_string(at.z()) +
                         " m) with the needle pointing down; move the phantom (phantom.centre_x_m, "
                         "phantom.surface_z_m) nearer the arm");
  }
  c = v;
  return Status::ok();
}

}  // namespace falconry::app
