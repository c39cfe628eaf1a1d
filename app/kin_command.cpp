#include "app/kin_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <stdexcept>
#include <vector>

#include "devices/falcon/falcon_kinematics.hpp"

namespace falconry::app {

namespace {

using nlohmann::json;
using namespace falconry::devices;

struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr const char* kTooLarge =
    "\"motor_commands\" cannot be computed: the force or torque asked is too large to compute with; give values "
    "of a few newtons (newton metres)";

Vec3 vec3_field(const json& request, const char* key) {
  if (!request.contains(key)) throw BadRequest(std::string("missing '") + key + "': an array of 3 numbers");
  const json& v = request.at(key);
  if (!v.is_array() || v.size() != 3) throw BadRequest(std::string("'") + key + "' must be an array of 3 numbers");
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) throw BadRequest(std::string("'") + key + "' must be an array of 3 numbers");
    out[i] = v[i].get<double>();
  }
  if (!out.allFinite()) throw BadRequest(std::string("'") + key + "' must hold finite numbers");
  return out;
}

std::array<Vec3, 2> vec3_pair(const json& request, const char* key) {
  if (!request.contains(key)) throw BadRequest(std::string("missing '") + key + "': two arrays of 3 numbers");
  const json& v = request.at(key);
  if (!v.is_array() || v.size() != 2) throw BadRequest(std::string("'") + key + "' must be two arrays of 3 numbers");
  std::array<Vec3, 2> out;
  for (int i = 0; i < 2; ++i) {
    const json one = {{key, v[i]}};
    out[i] = vec3_field(one, key);
  }
  return out;
}

json to_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// motor commands that could not be computed (a torque beyond double precision
// once in counts) are refused, not answered as a zero command
const MotorCommands& computed(const MotorCommands& c) {
  if (c.scale == 0.0) throw BadRequest(kTooLarge);
  return c;
}

json to_json(const MotorCommands& c) { return json::array({c.counts[0], c.counts[1], c.counts[2]}); }

json to_json_rows(const Mat3& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

json falcon_from_encoders(const FalconModel& model, const Vec3& encoders) {
  Vec3 theta;
  for (int i = 0; i < 3; ++i) theta[i] = encoder_to_angle_rad(model, encoders[i]);
  FalconFkState cold;
  const FkResult fk = forward_kinematics(model, theta, cold);
  json out;
  out["angles_rad"] = to_json(theta);
  out["converged"] = fk.status == FkStatus::converged;
  if (fk.status == FkStatus::converged) {
    out["position_m"] = to_json(fk.position_m);
    out["device_position_m"] = to_json(mechanism_to_device(model, fk.position_m));
  } else {
    out["reason"] = std::string(to_string(fk.status)) + " after " + std::to_string(fk.iterations) +
                    " iterations: these angles are not those of a reachable position";
  }
  return out;
}

json falcon_from_position(const FalconModel& model, const json& request) {
  const Vec3 p = vec3_field(request, "position_m");
  const bool with_force = request.contains("force_N");
  const Vec3 force = with_force ? vec3_field(request, "force_N") : Vec3::Zero();
  FalconIk ik;
  const IkStatus status = inverse_kinematics(model, p, ik);
  Mat3 J;
  json out;
  if (status != IkStatus::ok || !forward_jacobian(ik, J)) {
    out["reachable"] = false;
    out["reason"] = status == IkStatus::ok ? "singular" : to_string(status);
    return out;
  }
  if (!model.within_travel(ik.theta_rad)) {
    const FalconGeometry& g = model.geometry();
    out["reachable"] = false;
    out["reason"] = "outside the arm travel (" + std::to_string(int(g.arm_travel_min_deg)) + " to " +
                    std::to_string(int(g.arm_travel_max_deg)) + " degrees)";
    return out;
  }
  out["angles_rad"] = to_json(ik.theta_rad);
  Vec3 encoders;
  for (int i = 0; i < 3; ++i) encoders[i] = angle_to_encoder(model, ik.theta_rad[i]);
  out["encoders"] = to_json(encoders);
  out["jacobian"] = to_json_rows(J);
  out["reachable"] = true;
  if (with_force) {
    const Vec3 tau = joint_torques_Nm(J, force);
    const MotorCommands cmd = computed(motor_commands(tau));
    out["torques_Nm"] = to_json(tau);
    out["motor_commands"] = to_json(cmd);
    out["saturated"] = cmd.saturated;
  }
  return out;
}

// A Falcon's mechanism-frame position from encoders or given directly, with its Jacobian.
struct FalconSample {
  Vec3 position_mech_m;
  Mat3 dx_dtheta;
};

// `which`: the stylus' Falcon 1 or 2, or -1 for the wrist's one Falcon
FalconSample falcon_sample(const FalconModel& model, const Vec3* encoders, const Vec3* position, int which) {
  const std::string name = which < 0 ? std::string("the Falcon") : "Falcon " + std::to_string(which + 1);
  Vec3 p;
  if (encoders) {
    Vec3 theta;
    for (int i = 0; i < 3; ++i) theta[i] = encoder_to_angle_rad(model, (*encoders)[i]);
    FalconFkState cold;
    const FkResult fk = forward_kinematics(model, theta, cold);
    if (fk.status != FkStatus::converged) throw BadRequest(name + ": encoders are not those of a reachable position");
    p = fk.position_m;
  } else {
    p = *position;
  }
  FalconIk ik;
  Mat3 J;
  if (inverse_kinematics(model, p, ik) != IkStatus::ok || !forward_jacobian(ik, J)) {
    throw BadRequest(name + ": position is out of reach");
  }
  // as a single Falcon's answer says: a solution past the arms' stops is no pose
  if (!model.within_travel(ik.theta_rad)) {
    const FalconGeometry& g = model.geometry();
    throw BadRequest(name + ": position is outside the arm travel (" + std::to_string(int(g.arm_travel_min_deg)) +
                     " to " + std::to_string(int(g.arm_travel_max_deg)) + " degrees)");
  }
  return {p, J};
}

json quaternion_json(const Eigen::Quaterniond& q) { return json::array({q.w(), q.x(), q.y(), q.z()}); }

json dual_falcon(const KinModels& m, const json& request) {
  const bool has_enc = request.contains("encoders");
  if (has_enc == request.contains("positions_m")) {
    throw BadRequest("give exactly one of \"positions_m\" or \"encoders\" (two arrays of 3)");
  }
  const std::array<Vec3, 2> given = vec3_pair(request, has_enc ? "encoders" : "positions_m");
  std::array<FalconSample, 2> falcon;
  std::array<Vec3, 2> p_dev;
  for (int i = 0; i < 2; ++i) {
    falcon[i] = falcon_sample(m.falcon, has_enc ? &given[i] : nullptr, has_enc ? nullptr : &given[i], i);
    p_dev[i] = mechanism_to_device(m.falcon, falcon[i].position_mech_m);
  }
  const StylusPose pose = stylus_pose(m.dual, p_dev[0], p_dev[1]);
  json out;
  out["handle_m"] = to_json(pose.handle_m);
  out["axis"] = to_json(pose.axis);
  out["quaternion_wxyz"] = quaternion_json(pose.orientation);
  out["joint_a_m"] = to_json(pose.joint_a_m);
  out["joint_b_m"] = to_json(pose.joint_b_m);
  out["link_length_m"] = pose.link_length_m;
  out["length_drift_m"] = pose.length_drift_m;
  const bool f = request.contains("force_N"), t = request.contains("torque_Nm");
  if (f || t) {
    const Vec3 force = f ? vec3_field(request, "force_N") : Vec3::Zero();
    const Vec3 torque = t ? vec3_field(request, "torque_Nm") : Vec3::Zero();
    const StylusWrench w = distribute_wrench(m.dual, pose, force, torque);
    const DualMotorCommands c = dual_motor_commands({falcon[0].dx_dtheta, falcon[1].dx_dtheta}, w.falcon_forces_N);
    if (c.scale == 0.0 || !std::isfinite(c.scale)) throw BadRequest(kTooLarge);
    out["joint_forces_N"] = json::array({to_json(w.joint_forces_N[0]), to_json(w.joint_forces_N[1])});
    out["falcon_forces_N"] = json::array({to_json(device_vector_to_mechanism(w.falcon_forces_N[0])),
                                          to_json(device_vector_to_mechanism(w.falcon_forces_N[1]))});
    out["motor_commands"] = json::array({to_json(c.falcons[0]), to_json(c.falcons[1])});
    out["unrendered_roll_Nm"] = w.unrendered_roll_Nm;
    out["saturation_scale"] = c.scale;
  }
  return out;
}


json falcon_wrist(const KinModels& m, const json& request) {
  const Vec3 p = vec3_field(request, "position_m");
  const Vec3 q = vec3_field(request, "wrist_angles_rad");
  for (int i = 0; i < 3; ++i) {
    if (q[i] < m.wrist.joint_min_rad[i] || q[i] > m.wrist.joint_max_rad[i]) {
      char why[160];
      std::snprintf(why, sizeof why, "'wrist_angles_rad' q%d = %g is outside the joint's travel (%g to %g rad)", 4 + i,
                    q[i], m.wrist.joint_min_rad[i], m.wrist.joint_max_rad[i]);
      throw BadRequest(why);
    }
  }
  const FalconSample falcon = falcon_sample(m.falcon, nullptr, &p, -1);
  const Mat3 Jw = wrist_jacobian(q);
  json out;
  out["tool_position_m"] = to_json(wrist_tool_position_m(m.wrist, p));
  out["rotation"] = to_json_rows(wrist_rotation(q));
  out["jacobian_w"] = to_json_rows(Jw);
  const bool f = request.contains("force_N"), t = request.contains("torque_Nm");
  if (f || t) {
    const Vec3 force = f ? vec3_field(request, "force_N") : Vec3::Zero();
    const Vec3 torque = t ? vec3_field(request, "torque_Nm") : Vec3::Zero();
    // eq. (11): the two blocks map separately
    const Vec3 tau_falcon = joint_torques_Nm(falcon.dx_dtheta, force);
    const WristCurrents wrist = wrist_currents(m.wrist, Jw.transpose() * torque);
    out["falcon_torques_Nm"] = to_json(tau_falcon);
    out["wrist_torques_Nm"] = to_json(wrist.torque_Nm);
    out["motor_commands"] = to_json(computed(motor_commands(tau_falcon)));
    out["wrist_currents_A"] = to_json(wrist.current_A);
    // as the Falcon's commands are: cut to the motors' current limit, all three by one scale
    out["wrist_saturated"] = wrist.saturated;
    out["wrist_scale"] = wrist.scale;
  }
  return out;
}

// a key a device's request does not read is refused with the keys it does
// (a misspelt "force_n" must not be answered as if no force were asked)
void only_keys(const json& request, const std::string& device, std::initializer_list<const char*> keys) {
  for (const auto& item : request.items()) {
    const std::string& key = item.key();  // named, not a structured binding: clang 14 cannot capture one
    if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) != keys.end()) continue;
    std::string known;
    for (const char* k : keys) known += std::string(known.empty() ? "" : ", ") + '"' + k + '"';
    throw BadRequest("unknown key " + json(key).dump() + " for " + json(device).dump() + "; its keys are " + known);
  }
}

json answer(const KinModels& m, const json& request) {
  if (!request.is_object()) throw BadRequest("each line must be a JSON object");
  if (!request.contains("device") || !request["device"].is_string()) {
    throw BadRequest("missing \"device\": one of \"falcon\", \"dual-falcon\", \"falcon-wrist\"");
  }
  const std::string device = request["device"].get<std::string>();
  const FalconModel& model = m.falcon;
  if (device == "dual-falcon") {
    only_keys(request, device, {"device", "positions_m", "encoders", "force_N", "torque_Nm"});
    return dual_falcon(m, request);
  }
  if (device == "falcon-wrist") {
    only_keys(request, device, {"device", "position_m", "wrist_angles_rad", "force_N", "torque_Nm"});
    return falcon_wrist(m, request);
  }
  if (device != "falcon") {
    // quoted as JSON writes it: a control character (a NUL) escaped, not cutting the message
    throw BadRequest("unknown device " + json(device).dump() + "; one of \"falcon\", \"dual-falcon\", \"falcon-wrist\"");
  }
  only_keys(request, device, {"device", "encoders", "position_m", "force_N"});
  const bool has_enc = request.contains("encoders");
  const bool has_pos = request.contains("position_m");
  if (has_enc == has_pos) throw BadRequest("give exactly one of \"encoders\" or \"position_m\"");
  if (has_enc) {
    if (request.contains("force_N")) throw BadRequest("\"force_N\" goes with \"position_m\", not \"encoders\"");
    return falcon_from_encoders(model, vec3_field(request, "encoders"));
  }
  return falcon_from_position(model, request);
}

// the first number of an answer that is not finite, as its key (with an
// index), or empty
std::string non_finite(const json& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return where;
  if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      if (std::string w = non_finite(value, key); !w.empty()) return w;
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (std::string w = non_finite(j[i], where + "[" + std::to_string(i) + "]"); !w.empty()) return w;
  }
  return {};
}

// the line as JSON; a key given twice in one object is refused (the reader
// would keep the last and drop the first without a word)
json parse_request(const std::string& line) {
  std::vector<std::set<std::string>> open;  // the keys of each object being read
  std::string twice;
  json request = json::parse(line, [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) open.emplace_back();
    else if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    else if (event == json::parse_event_t::key && !open.empty() && twice.empty() &&
             !open.back().insert(parsed.get<std::string>()).second)
      twice = parsed.get<std::string>();
    return true;
  });
  if (!twice.empty()) throw BadRequest("the key " + json(twice).dump() + " is given twice; give each key once");
  return request;
}

}  // namespace

std::string kin_answer(const KinModels& models, const std::string& line) {
  json out;
  try {
    // the JSON reader stops at a NUL, and would take what came before it for the whole line
    if (const auto nul = line.find('\0'); nul != std::string::npos)
      throw BadRequest("not valid JSON: a NUL byte at byte " + std::to_string(nul + 1) + " of the line");
    out = answer(models, parse_request(line));
    if (const std::string field = non_finite(out, ""); !field.empty()) {
      out = json{{"error", "\"" + field +
                               "\" of the answer is not finite: the force or torque asked is too large to "
                               "compute with; give values of a few newtons (newton metres)"}};
    }
  } catch (const json::parse_error& e) {
    out = json{{"error", std::string("not valid JSON: ") + e.what()}};
  } catch (const json::out_of_range&) {
    // the reader's own words name its exception; these say what to do
    out = json{{"error", "a number too large to read (beyond 1.8e308): give values of a few newtons, metres or "
                         "radians"}};
  } catch (const std::exception& e) {
    out = json{{"error", e.what()}};
  }
  // a request's bad bytes echoed in an error are replaced, never thrown
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

namespace {

// the next line of `in`, of at most kMaxKinLineBytes (the rest of a longer one
// is skipped, not kept: an endless line must not take all memory); false at
// the end of input
bool read_line(std::istream& in, std::string& line, bool& too_long) {
  line.clear();
  too_long = false;
  std::streambuf* buf = in.rdbuf();
  bool any = false;
  for (int c = buf->sbumpc(); c != std::char_traits<char>::eof(); c = buf->sbumpc()) {
    any = true;
    if (c == '\n') return true;
    if (line.size() < kMaxKinLineBytes) line.push_back(static_cast<char>(c));
    else too_long = true;
  }
  in.setstate(std::ios::eofbit);
  return any;
}

}  // namespace

int run_kin(const KinModels& models, std::istream& in, std::ostream& out, bool (*stop)()) {
  int errors = 0;
  std::string line;
  bool too_long = false;
  while (out && !(stop && stop()) && read_line(in, line, too_long)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string reply = too_long ? "{\"error\":\"a line longer than " + std::to_string(kMaxKinLineBytes) +
                                             " bytes: each line must be one JSON request\"}"
                              : line.find_first_not_of(" \t") == std::string::npos
                                  ? std::string("{\"error\":\"an empty line: each line must be one JSON object\"}")
                                  : kin_answer(models, line);
    if (reply.rfind("{\"error\"", 0) == 0) ++errors;
    out << reply << '\n' << std::flush;
  }
  return errors;
}

}  // namespace falconry::app
