#include "app/kin_command.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "devices/falcon_kinematics.hpp"

namespace falconry::app {
namespace {

using nlohmann::json;

const devices::FalconModel& model() {
  static const devices::FalconModel m;
  return m;
}

json ask(const std::string& line) { return json::parse(kin_answer(model(), line)); }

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
  EXPECT_EQ(run_kin(model(), in, out), 7);
  std::istringstream lines(out.str());
  std::string line;
  std::vector<json> replies;
  while (std::getline(lines, line)) replies.push_back(json::parse(line));
  ASSERT_EQ(replies.size(), 8u);
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(replies[i].contains("error")) << replies[i].dump();
  EXPECT_NE(replies[1]["error"].get<std::string>().find("array of 3"), std::string::npos);
  EXPECT_NE(replies[2]["error"].get<std::string>().find("toaster"), std::string::npos);
  EXPECT_TRUE(replies[7]["converged"].get<bool>()) << "the last, good line is still answered";
}

}  // namespace
}  // namespace falconry::app
