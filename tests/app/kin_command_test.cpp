#include "app/kin_command.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "devices/falcon/falcon_kinematics.hpp"

namespace falconry::app {
namespace {

using nlohmann::json;

const KinModels& models() {
  static const KinModels m;
  return m;
}
const devices::FalconModel& model() { return models().falcon; }

json ask(const std::string& line) { return json::parse(kin_answer(models(), line)); }

// each line of kin's output, parsed (each must be valid JSON)
std::vector<json> replies_of(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  std::vector<json> replies;
  while (std::getline(lines, line)) replies.push_back(json::parse(line));
  return replies;
}

TEST(KinCommand, EncodersGiveAnglesAndPositionInBothFrames) {
  const json r = ask(R"({"device":"falcon","encoders":[0,0,0]})");
  ASSERT_TRUE(r["converged"].get<bool>()) << r.dump();
  for (double a : r["angles_rad"]) EXPECT_NEAR(a, 35.0 * M_PI / 180.0, 1e-12);
  // count 0 on every arm is a point on the axis
  EXPECT_NEAR(r["position_m"][0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(r["position_m"][1].get<double>(), 0.0, 1e-12);
  const double z = r["position_m"][2];
  EXPECT_NEAR(r["device_position_m"][0].get<double>(), z - model().workspace_centre_m().z(), 1e-12);
}

TEST(KinCommand, PositionGivesAnglesEncodersAndJacobianThatRoundTrip) {
  const json r = ask(R"({"device":"falcon","position_m":[0.01,-0.02,0.13]})");
  ASSERT_TRUE(r["reachable"].get<bool>()) << r.dump();
  ASSERT_EQ(r["jacobian"].size(), 3u);
  // encoders -> position again
  json back_req = {{"device", "falcon"}, {"encoders", r["encoders"]}};
  const json back = ask(back_req.dump());
  ASSERT_TRUE(back["converged"].get<bool>());
  EXPECT_NEAR(back["position_m"][0].get<double>(), 0.01, 1e-9);
  EXPECT_NEAR(back["position_m"][1].get<double>(), -0.02, 1e-9);
  EXPECT_NEAR(back["position_m"][2].get<double>(), 0.13, 1e-9);
}

TEST(KinCommand, ForceAddsTorquesAndSaturatedCommands) {
  const json r = ask(R"({"device":"falcon","position_m":[0,0,0.12],"force_N":[0,0,50]})");
  ASSERT_TRUE(r.contains("torques_Nm"));
  ASSERT_TRUE(r["saturated"].get<bool>());
  int peak = 0;
  for (int c : r["motor_commands"]) peak = std::max(peak, std::abs(c));
  EXPECT_EQ(peak, 4095);
  // -10000 tau for a small force
  const json s = ask(R"({"device":"falcon","position_m":[0,0,0.12],"force_N":[0,0,1]})");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s["motor_commands"][i].get<int>(), std::lround(-10000.0 * s["torques_Nm"][i].get<double>()));
  }
}

TEST(KinCommand, UnreachableSaysSoInsteadOfNaN) {
  const json r = ask(R"({"device":"falcon","position_m":[0,0,0.5]})");
  EXPECT_FALSE(r["reachable"].get<bool>());
  EXPECT_EQ(r["reason"], "out of reach");
  EXPECT_FALSE(r.contains("angles_rad"));
  const json f = ask(R"({"device":"falcon","encoders":[20000,-20000,0]})");
  EXPECT_FALSE(f["converged"].get<bool>());
  EXPECT_FALSE(f.contains("position_m"));
}

TEST(KinCommand, DualFalconPoseAndWrench) {
  const double c = model().workspace_centre_m().z();
  json req = {{"device", "dual-falcon"},
              {"positions_m", {{0.0, 0.0, c + 0.01}, {0.0, 0.0, c}}},
              {"force_N", {0.0, 0.0, -2.0}},
              {"torque_Nm", {0.0, 0.1, 0.02}}};
  const json r = ask(req.dump());
  ASSERT_FALSE(r.contains("error")) << r.dump();
  // Falcon 1 pulled 1 cm toward the user moves joint A by +1 cm in x
  EXPECT_NEAR(r["joint_a_m"][0].get<double>(), 0.01, 1e-9);
  EXPECT_NEAR(r["joint_a_m"][2].get<double>(), 0.0826, 1e-9);
  EXPECT_NEAR(r["link_length_m"].get<double>(), std::hypot(0.01, 0.1652), 1e-9);
  ASSERT_EQ(r["quaternion_wxyz"].size(), 4u);
  const Vec3 fa(r["joint_forces_N"][0][0], r["joint_forces_N"][0][1], r["joint_forces_N"][0][2]);
  const Vec3 fb(r["joint_forces_N"][1][0], r["joint_forces_N"][1][1], r["joint_forces_N"][1][2]);
  EXPECT_LT((fa + fb - Vec3(0, 0, -2.0)).norm(), 1e-12);
  EXPECT_NE(r["unrendered_roll_Nm"].get<double>(), 0.0);
  ASSERT_EQ(r["motor_commands"].size(), 2u);
  // encoders give the same pose
  json enc_req = {{"device", "dual-falcon"}, {"encoders", json::array()}};
  for (int i = 0; i < 2; ++i) {
    const json e = ask(json{{"device", "falcon"}, {"position_m", req["positions_m"][i]}}.dump());
    enc_req["encoders"].push_back(e["encoders"]);
  }
  const json r2 = ask(enc_req.dump());
  EXPECT_NEAR(r2["handle_m"][0].get<double>(), r["handle_m"][0].get<double>(), 1e-9);
}

TEST(KinCommand, FalconWristInTheSeedsFrame) {
  const json r = ask(R"({"device":"falcon-wrist","position_m":[0.0,0.0,0.12],"wrist_angles_rad":[0,0,0],)"
                     R"("force_N":[0,0,1],"torque_Nm":[0.05,0,0.02]})");
  ASSERT_FALSE(r.contains("error")) << r.dump();
  // at zero angles R = R(F A_c) and J_SW_omega = [[0,0,0],[1,0,1],[0,1,0]]
  EXPECT_EQ(r["rotation"], json::parse("[[1.0,0.0,0.0],[0.0,0.0,1.0],[0.0,-1.0,0.0]]"));
  EXPECT_EQ(r["jacobian_w"], json::parse("[[0.0,0.0,-0.0],[1.0,0.0,1.0],[0.0,1.0,0.0]]"));
  EXPECT_NEAR(r["tool_position_m"][2].get<double>(), 0.12 + models().wrist.offset_z_m, 1e-15);
  EXPECT_EQ(r["wrist_torques_Nm"][0].get<double>(), 0.0) << "no y torque, nothing on joint 4";
  // joint 5's axis is z of F, joint 6's lines up with joint 4's at zero angles
  EXPECT_NEAR(r["wrist_torques_Nm"][1].get<double>(), 0.02, 1e-15);
  EXPECT_EQ(r["wrist_torques_Nm"][2].get<double>(), 0.0);
  ASSERT_EQ(r["wrist_currents_A"].size(), 3u);
  ASSERT_EQ(r["motor_commands"].size(), 3u);
}

TEST(KinCommand, BadLinesGetAnErrorAndTheRunGoesOn) {
  std::istringstream in(
      "not json\n"
      "{\"device\":\"falcon\",\"encoders\":[1,2]}\n"
      "{\"device\":\"toaster\",\"encoders\":[1,2,3]}\n"
      "{\"encoders\":[1,2,3]}\n"
      "[1,2,3]\n"
      "{\"device\":\"falcon\",\"encoders\":[1,2,3],\"position_m\":[0,0,0.1]}\n"
      "{\"device\":\"falcon\",\"position_m\":[0,\"a\",0.1]}\n"
      "{\"device\":\"falcon\",\"encoders\":[0,0,0]}\n");
  std::ostringstream out;
  EXPECT_EQ(run_kin(models(), in, out), 7);
  const std::vector<json> replies = replies_of(out.str());
  ASSERT_EQ(replies.size(), 8u);
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(replies[i].contains("error")) << replies[i].dump();
  EXPECT_NE(replies[1]["error"].get<std::string>().find("array of 3"), std::string::npos);
  EXPECT_NE(replies[2]["error"].get<std::string>().find("toaster"), std::string::npos);
  EXPECT_TRUE(replies[7]["converged"].get<bool>()) << "the last, good line is still answered";
}

// a NUL ended the line for the JSON reader (`{...}\0junk` was answered as
// valid), and a line had no length limit (an endless one took all memory)
TEST(KinCommand, ANulByteOrAnOverlongLineIsAnErrorAndTheNextLineIsAnswered) {
  const std::string good = "{\"device\":\"falcon\",\"encoders\":[0,0,0]}";
  std::istringstream in(good + std::string(1, '\0') + "junk\n" + std::string(kMaxKinLineBytes + 10, ' ') + good +
                        "\n" + good + "\n");
  std::ostringstream out;
  EXPECT_EQ(run_kin(models(), in, out), 2);
  const std::vector<json> replies = replies_of(out.str());
  ASSERT_EQ(replies.size(), 3u) << out.str();
  EXPECT_NE(replies[0]["error"].get<std::string>().find("a NUL byte at byte " + std::to_string(good.size() + 1) + " of"), std::string::npos) << replies[0];
  EXPECT_NE(replies[1]["error"].get<std::string>().find("a line longer than 65536 bytes"), std::string::npos)
      << replies[1];
  EXPECT_TRUE(replies[2]["converged"].get<bool>());
}

// a device name with a NUL in it (JSON's \u0000) cut the error there, and the
// list of devices with it
TEST(KinCommand, AnUnknownDeviceIsQuotedWhole) {
  const json reply = json::parse(kin_answer(models(), "{\"device\":\"to\\u0000aster\"}"));
  const std::string error = reply["error"].get<std::string>();
  EXPECT_NE(error.find("unknown device \"to\\u0000aster\""), std::string::npos) << error;
  EXPECT_NE(error.find("\"falcon-wrist\""), std::string::npos) << error;
}

TEST(KinCommand, EveryLineIsAnsweredWhateverItsBytes) {
  // raw bytes the error would quote: é, a lone continuation byte, a NUL, 0xff
  std::istringstream in(std::string("{\xc3\xa9}\n{\x80}\n{\"device\":\"fal") + '\0' + "con\"}\n\xff\xfe\n" +
                        "{\"device\":\"falcon\",\"encoders\":[0,0,0]}\n");
  std::ostringstream out;
  EXPECT_EQ(run_kin(models(), in, out), 4);
  const std::vector<json> replies = replies_of(out.str());
  ASSERT_EQ(replies.size(), 5u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(replies[i].contains("error")) << replies[i].dump();
  EXPECT_TRUE(replies[4]["converged"].get<bool>());
}

TEST(KinCommand, AnAnswerThatCannotBeComputedIsRefusedNamingTheField) {
  const std::string at = "\"position_m\":[0,0,0.12]";
  for (const std::string& request : std::vector<std::string>{
           "{\"device\":\"falcon\"," + at + ",\"force_N\":[1e308,1e308,0]}",
        "{\"device\":\"dual-falcon\",\"positions_m\":[[0,0,0.12],[0,0,0.12]],\"force_N\":[1e308,0,0],"
        "\"torque_Nm\":[0,0,1e308]}",
        "{\"device\":\"falcon-wrist\"," + at + ",\"wrist_angles_rad\":[0,0,0],\"force_N\":[1e308,0,0],"
        "\"torque_Nm\":[0,0,1e308]}"}) {
    const json reply = ask(request);
    ASSERT_TRUE(reply.contains("error")) << request << " -> " << reply.dump();
    const std::string e = reply["error"].get<std::string>();
    EXPECT_TRUE(e.find("motor_commands") != std::string::npos || e.find("wrist_currents_A") != std::string::npos ||
                e.find("torques_Nm") != std::string::npos || e.find("forces_N") != std::string::npos)
        << e;
    EXPECT_NE(e.find("too large"), std::string::npos) << e;
    EXPECT_EQ(kin_answer(models(), request).find("null"), std::string::npos) << "never a null number";
  }
  // large but computable: saturated commands, said so
  const json big = ask("{\"device\":\"falcon\"," + at + ",\"force_N\":[1e300,0,0]}");
  ASSERT_TRUE(big.contains("motor_commands")) << big.dump();
  EXPECT_TRUE(big["saturated"].get<bool>());
}

TEST(KinCommand, AMissingFieldIsNamed) {
  const json reply = ask("{\"device\":\"falcon-wrist\",\"wrist_angles_rad\":[0,0,0]}");
  ASSERT_TRUE(reply.contains("error"));
  EXPECT_EQ(reply["error"].get<std::string>(), "missing 'position_m': an array of 3 numbers");
}

// what a single Falcon's answer refuses, the composite devices' do too: a
// position past the arms' stops, a wrist angle past its joint's travel; and a
// wrist torque cut to the motors' current limit says so
TEST(KinCommand, TheCompositeDevicesRefuseWhatTheyCannotReachAndSayWhatTheyCut) {
  const json alone = ask("{\"device\":\"falcon\",\"position_m\":[0,0,0.06]}");
  ASSERT_FALSE(alone["reachable"].get<bool>()) << alone.dump();
  const json stylus = ask("{\"device\":\"dual-falcon\",\"positions_m\":[[0,0,0.06],[0,0,0.12]]}");
  EXPECT_NE(stylus.value("error", "").find("Falcon 1: position is outside the arm travel"), std::string::npos)
      << stylus.dump();
  const json wrist = ask("{\"device\":\"falcon-wrist\",\"position_m\":[0,0,0.06],\"wrist_angles_rad\":[0,0.9,0]}");
  EXPECT_NE(wrist.value("error", "").find("outside the arm travel"), std::string::npos) << wrist.dump();
  const json bent = ask("{\"device\":\"falcon-wrist\",\"position_m\":[0,0,0.12],\"wrist_angles_rad\":[0,100,0]}");
  EXPECT_NE(bent.value("error", "").find("q5 = 100 is outside the joint's travel"), std::string::npos) << bent.dump();
  const std::string at = "\"device\":\"falcon-wrist\",\"position_m\":[0,0,0.12],\"wrist_angles_rad\":[0,0.9,0]";
  const json hard = ask("{" + at + ",\"torque_Nm\":[1,1,1]}");
  ASSERT_TRUE(hard.contains("wrist_saturated")) << hard.dump();
  EXPECT_TRUE(hard["wrist_saturated"].get<bool>());
  EXPECT_LT(hard["wrist_scale"].get<double>(), 1.0);
  const json light = ask("{" + at + ",\"torque_Nm\":[0,0.01,0]}");
  EXPECT_FALSE(light["wrist_saturated"].get<bool>()) << light.dump();
  // the wrist's one Falcon is not "Falcon 1"
  const json far = ask("{\"device\":\"falcon-wrist\",\"position_m\":[0,0,0.5],\"wrist_angles_rad\":[0,0.9,0]}");
  EXPECT_EQ(far.value("error", "").rfind("the Falcon: ", 0), 0u) << far.dump();
  // a number beyond a double: said what to do, not in the JSON library's words
  const json huge = ask("{\"device\":\"falcon\",\"position_m\":[0,0,1e400]}");
  EXPECT_EQ(huge.value("error", "").rfind("a number too large to read", 0), 0u) << huge.dump();
}

// a misspelt key (force_n for force_N) is not answered as a request without
// a force, and a key given twice is not read as its last value
TEST(KinCommand, AnUnknownOrRepeatedKeyIsRefusedNamingIt) {
  const std::string at = "\"device\":\"falcon\",\"position_m\":[0,0,0.12]";
  const json misspelt = ask("{" + at + ",\"force_n\":[0,0,1]}");
  ASSERT_TRUE(misspelt.contains("error")) << misspelt.dump();
  EXPECT_EQ(misspelt["error"].get<std::string>(),
            "unknown key \"force_n\" for \"falcon\"; its keys are \"device\", \"encoders\", \"position_m\", \"force_N\"");
  const json stylus = ask("{\"device\":\"dual-falcon\",\"positions_m\":[[0,0,0.12],[0,0,0.12]],\"torque\":[0,0,1]}");
  EXPECT_NE(stylus.value("error", "").find("unknown key \"torque\" for \"dual-falcon\""), std::string::npos)
      << stylus.dump();
  const json wrist = ask("{\"device\":\"falcon-wrist\",\"position_m\":[0,0,0.12],\"wrist_angles\":[0,0,0]}");
  EXPECT_NE(wrist.value("error", "").find("\"wrist_angles_rad\""), std::string::npos) << wrist.dump();

  const json twice = ask("{" + at + ",\"force_N\":[0,0,1],\"force_N\":[0,0,2]}");
  ASSERT_TRUE(twice.contains("error")) << twice.dump();
  EXPECT_EQ(twice["error"].get<std::string>(), "the key \"force_N\" is given twice; give each key once");
  // the same request naming each key once is answered
  EXPECT_TRUE(ask("{" + at + ",\"force_N\":[0,0,1]}").contains("motor_commands"));
}

}  // namespace
}  // namespace falconry::app
