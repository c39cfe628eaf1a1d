#include "scenes/needle/needle_config.hpp"

namespace falconry::scenes {

namespace {

using P = Param<NeedleConfig>;
constexpr Origin chosen = Origin::chosen, seed = Origin::seed;
constexpr Use setup = Use::setup;

// the twelve numbers of a tissue layer, declared once for the skin and the wax
template <std::size_t L>
void add_layer(std::vector<P>& t, const std::string& name) {
  const std::string s = name + ".";
  auto add = [&](const char* key, const char* label, const char* unit, double min, double max, const char* note,
                 double (*get)(const NeedleConfig&), void (*set)(NeedleConfig&, double)) {
    t.push_back({{s + key, name + " " + label, unit, min, max, chosen, note, setup}, get, set});
  };
  add("thickness_m", "thickness", "m", 0.0005, 0.2, "", FALCONRY_FIELD(NeedleConfig, tissue.layers[L].thickness_m));
  add("k1_N_m", "surface stiffness k1", "N/m", 0.0, 1e5, "before puncture, f = k1 z + k2 z^2 on the dimple z",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].k1_N_m));
  add("k2_N_m2", "surface stiffness k2", "N/m^2", 0.0, 1e8, "", FALCONRY_FIELD(NeedleConfig, tissue.layers[L].k2_N_m2));
  add("puncture_N", "puncture force", "N", 0.0, 20.0, "0: no surface to puncture, the layer is cut at once",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].puncture_N));
  add("coulomb_in_N_m", "shaft friction inserting", "N/m", 0.0, 1e4, "per metre of shaft (Okamura's C_p)",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].coulomb_in_N_m));
  add("coulomb_out_N_m", "shaft friction withdrawing", "N/m", 0.0, 1e4, "per metre of shaft (C_n)",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].coulomb_out_N_m));
  add("viscous_N_s_m2", "shaft viscous friction", "N s/m^2", 0.0, 1e5, "per metre of shaft (b)",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].viscous_N_s_m2));
  add("stick_N_m", "stick force", "N/m", 0.0, 1e4, "Karnopp: the most that sticking holds, per metre of shaft (D)",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].stick_N_m));
  add("stick_band_m_s", "stick band", "m/s", 0.0, 0.1,
      "below this speed the shaft sticks; the band is a slope up to the stick force. At 1 mm/s it made the stuck "
      "shaft a 560 N s/m damper behind the sensor's filter and the admittance loop chattered where each insertion "
      "turned round; at 4 mm/s it does not",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].stick_band_m_s));
  add("cutting_N", "cutting force", "N", 0.0, 10.0, "at the tip, advancing into uncut tissue",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].cutting_N));
  add("lateral_N_m2", "lateral stiffness", "N/m^2", 0.0, 1e7,
      "an inserted shaft held to the path it cut, per metre of shaft",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].lateral_N_m2));
  add("damping_N_s_m", "surface damping", "N s/m", 0.0, 100.0, "along the needle while the surface is pushed in",
      FALCONRY_FIELD(NeedleConfig, tissue.layers[L].damping_N_s_m));
}

std::vector<P> make_table() {
  std::vector<P> t = {
      // the teleoperation, in the panel
      {{"teleoperation.scheme", "scheme", "", 0.0, 1.0, seed,
        "uncoupled (seed 000, Fig. 6: the master shows the sensor's wrench) or coupled (Fig. 7: a spring-damper "
        "between master and slave); a switch blends over teleoperation.switch_s",
        Use::live, {"uncoupled", "coupled"}},
       FALCONRY_FIELD(NeedleConfig, scheme)},
      {{"teleoperation.translation_scale", "translation scaling", "", 0.2, 4.0, chosen,
        "the Falcon's few centimetres are the insertion's"},
       FALCONRY_FIELD(NeedleConfig, translation_scale)},
      {{"teleoperation.rotation_k", "rotation scaling k", "", 0.5, 4.0, seed,
        "seed 000, section 4: quaternion scaling with a constant k of 2"},
       FALCONRY_FIELD(NeedleConfig, rotation_k)},
      {{"teleoperation.force_gain", "force display gain", "", 0.0, 3.0, chosen,
        "displayed force = this times the slave-side force"},
       FALCONRY_FIELD(NeedleConfig, force_gain)},
      {{"teleoperation.torque_gain", "torque display gain", "", 0.0, 3.0, chosen,
        "and torque; not times k: k^2 Kc would be too stiff for the stylus"},
       FALCONRY_FIELD(NeedleConfig, torque_gain)},
      {{"admittance.stiffness_N_m", "controller stiffness K", "N/m", 10.0, 1000.0, seed,
        "seed 000, Table 1: controller stiffness <160.0, 5.0>"},
       FALCONRY_FIELD(NeedleConfig, admittance.stiffness.force)},
      {{"admittance.damping_N_s_m", "controller damping B", "N s/m", 1.0, 200.0, seed,
        "seed 000, Table 1: controller damping <30.0, 1.2>"},
       FALCONRY_FIELD(NeedleConfig, admittance.damping.force)},
      {{"admittance.stiffness_Nm_rad", "controller rotational stiffness K", "N m/rad", 0.2, 50.0, seed,
        "seed 000, Table 1: controller stiffness <160.0, 5.0>"},
       FALCONRY_FIELD(NeedleConfig, admittance.stiffness.moment)},
      {{"admittance.damping_Nm_s_rad", "controller rotational damping B", "N m s/rad", 0.05, 10.0, seed,
        "seed 000, Table 1: controller damping <30.0, 1.2>"},
       FALCONRY_FIELD(NeedleConfig, admittance.damping.moment)},
      {{"admittance.mass_kg", "controller mass M", "kg", 0.1, 10.0, chosen,
        "not in the seed: overdamped with Table 1's gains, about 0.1 s, stable at 1 kHz"},
       FALCONRY_FIELD(NeedleConfig, admittance.mass.force)},
      {{"coupling.stiffness_N_m", "coupling stiffness Kc", "N/m", 0.0, 1000.0, seed,
        "seed 000, Table 1: coupling stiffness <170.0, 4.0> (the coupled scheme only)"},
       FALCONRY_FIELD(NeedleConfig, coupling.stiffness.force)},
      {{"coupling.damping_N_s_m", "coupling damping Bc", "N s/m", 0.0, 50.0, seed,
        "seed 000, Table 1: coupling damping <5.0, 1.2>"},
       FALCONRY_FIELD(NeedleConfig, coupling.damping.force)},
      {{"coupling.stiffness_Nm_rad", "coupling rotational stiffness Kc", "N m/rad", 0.0, 20.0, seed,
        "seed 000, Table 1: coupling stiffness <170.0, 4.0>"},
       FALCONRY_FIELD(NeedleConfig, coupling.stiffness.moment)},
      {{"coupling.damping_Nm_s_rad", "coupling rotational damping Bc", "N m s/rad", 0.0, 5.0, seed,
        "seed 000, Table 1: coupling damping <5.0, 1.2>"},
       FALCONRY_FIELD(NeedleConfig, coupling.damping.moment)},
      {{"coupling.master_damping_N_s_m", "coupling damping on the master", "N s/m", 0.0, 50.0, chosen,
        "the part of Bc the master displays (Table 1's Bc acts on the slave)"},
       FALCONRY_FIELD(NeedleConfig, coupling.displayed_damping.force)},
      {{"coupling.master_damping_Nm_s_rad", "coupling rotational damping on the master", "N m s/rad", 0.0, 5.0,
        chosen,
        "none: Table 1's 1.2 on the stylus' differentiated rate, times k, buzzed at 67 Hz at the torque limit "
        "(0.13-0.16 N m rms, a third of the ticks limited); 0.15 still buzzed; the rotational Bc acts on the slave"},
       FALCONRY_FIELD(NeedleConfig, coupling.displayed_damping.moment)},
      {{"sensor.cutoff_Hz", "F/T sensor filter", "Hz", 5.0, 400.0, chosen, "its first-order low-pass filter"},
       FALCONRY_FIELD(NeedleConfig, sensor_cutoff_Hz)},
      {{"sensor.noise_N", "F/T sensor noise", "N", 0.0, 0.2, chosen,
        "white noise per axis, of a small six-axis sensor's resolution"},
       FALCONRY_FIELD(NeedleConfig, sensor_noise_N)},
      // set up with the scene
      {{"teleoperation.switch_s", "scheme switch time", "s", 0.0, 5.0, chosen,
        "a scheme switch blends the coupling in or out over this long", setup},
       FALCONRY_FIELD(NeedleConfig, switch_s)},
      {{"admittance.inertia_kg_m2", "controller inertia I", "kg m^2", 1e-4, 1.0, chosen,
        "not in the seed: chosen with the mass", setup},
       FALCONRY_FIELD(NeedleConfig, admittance.mass.moment)},
      {{"sensor.noise_Nm", "F/T sensor torque noise", "N m", 0.0, 0.01, chosen, "white noise per axis", setup},
       FALCONRY_FIELD(NeedleConfig, sensor_noise_Nm)},
      {{"phantom.surface_z_m", "phantom top", "m", 0.005, 0.3, chosen,
        "its top above the table: 2 mm of skin over 40 mm of wax", setup},
       FALCONRY_FIELD(NeedleConfig, tissue.surface_z_m)},
      {{"phantom.centre_x_m", "phantom centre x", "m", 0.1, 0.6, chosen,
        "30 cm out from the arm's base, along the arm's x", setup},
       FALCONRY_FIELD(NeedleConfig, tissue.centre_m.x())},
      {{"phantom.centre_y_m", "phantom centre y", "m", -0.4, 0.4, chosen, "", setup},
       FALCONRY_FIELD(NeedleConfig, tissue.centre_m.y())},
      {{"phantom.half_size_m", "phantom half size", "m", 0.01, 0.2, chosen, "a 12 cm square block", setup},
       FALCONRY_FIELD(NeedleConfig, tissue.half_size_m)},
      {{"phantom.hole_radius_m", "hole radius", "m", 0.0001, 0.01, chosen,
        "a new entry this close to an old puncture goes through it", setup},
       FALCONRY_FIELD(NeedleConfig, tissue.hole_radius_m)},
      {{"phantom.home_above_m", "needle's home above the skin", "m", 0.0, 0.05, chosen,
        "the needle's tip with the master at home: 10 mm over the skin", setup},
       FALCONRY_FIELD(NeedleConfig, home_above_m)},
  };
  add_layer<0>(t, "skin");
  add_layer<1>(t, "wax");
  const std::vector<P> arm = {
      {{"arm.tool_m", "needle length", "m", 0.02, 0.3, chosen, "flange to needle tip: a 10 cm needle", setup},
       FALCONRY_FIELD(NeedleConfig, arm.tool_m)},
      {{"arm.servo_time_constant_s", "joint servo lag", "s", 0.0005, 0.1, chosen,
        "the arm's joint servo: a first-order lag", setup},
       FALCONRY_FIELD(NeedleConfig, servo_time_constant_s)},
      {{"arm.joint_speed_rad_s", "joint speed limit", "rad/s", 0.1, 10.0, chosen,
        "shared by all joints, so a move that outruns it keeps its path", setup},
       FALCONRY_FIELD(NeedleConfig, joint_speed_rad_s)},
      {{"arm.reengage_m", "re-engage distance", "m", 0.0005, 0.05, chosen,
        "after an out-of-reach hold the arm follows again within this", setup},
       FALCONRY_FIELD(NeedleConfig, reengage_m)},
      {{"arm.reengage_rad", "re-engage angle", "rad", 0.01, 1.0, chosen, "and within this angle", setup},
       FALCONRY_FIELD(NeedleConfig, reengage_rad)},
  };
  t.insert(t.end(), arm.begin(), arm.end());
  return t;
}

}  // namespace

const std::vector<Param<NeedleConfig>>& needle_params() {
  static const std::vector<P> table = make_table();
  return table;
}

}  // namespace falconry::scenes
