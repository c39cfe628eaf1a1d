#include "app/kin_command.hpp"

#include <cmath>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "devices/falcon_kinematics.hpp"

namespace falconry::app {

namespace {

using nlohmann::json;
using namespace falconry::devices;

struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Vec3 vec3_field(const json& request, const char* key) {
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

json to_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json to_json(const Mat3& m) {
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
  out["jacobian"] = to_json(J);
  out["reachable"] = true;
  if (with_force) {
    const Vec3 tau = joint_torques_Nm(J, force);
    const MotorCommands cmd = motor_commands(tau);
    out["torques_Nm"] = to_json(tau);
    out["motor_commands"] = json::array({cmd.counts[0], cmd.counts[1], cmd.counts[2]});
    out["saturated"] = cmd.saturated;
  }
  return out;
}

json answer(const FalconModel& model, const json& request) {
  if (!request.is_object()) throw BadRequest("each line must be a JSON object");
  if (!request.contains("device") || !request["device"].is_string()) {
    throw BadRequest("missing \"device\": one of \"falcon\"");
  }
  const std::string device = request["device"].get<std::string>();
  if (device != "falcon") {
    throw BadRequest("unknown device \"" + device + "\"; this build knows \"falcon\"");
  }
  const bool has_enc = request.contains("encoders");
  const bool has_pos = request.contains("position_m");
  if (has_enc == has_pos) throw BadRequest("give exactly one of \"encoders\" or \"position_m\"");
  if (has_enc) {
    if (request.contains("force_N")) throw BadRequest("\"force_N\" goes with \"position_m\", not \"encoders\"");
    return falcon_from_encoders(model, vec3_field(request, "encoders"));
  }
  return falcon_from_position(model, request);
}

}  // namespace

std::string kin_answer(const FalconModel& model, const std::string& line) {
  json out;
  try {
    out = answer(model, json::parse(line));
  } catch (const json::parse_error& e) {
    out = json{{"error", std::string("not valid JSON: ") + e.what()}};
  } catch (const std::exception& e) {
    out = json{{"error", e.what()}};
  }
  return out.dump();
}

int run_kin(const FalconModel& model, std::istream& in, std::ostream& out) {
  int errors = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string reply = kin_answer(model, line);
    if (reply.rfind("{\"error\"", 0) == 0) ++errors;
    out << reply << '\n' << std::flush;
  }
  return errors;
}

}  // namespace falconry::app
