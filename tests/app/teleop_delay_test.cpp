// `falconry experiment teleop-delay` end to end, both ends of the link in one
// process on the simulated clock: the direct channel goes unstable through a
// long enough delay and the passivity layers do not, every run is the same,
// and bad input is exit code 2.
#include "app/teleop_delay.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/support/temp_path.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;
using falconry::testing::temp;

std::vector<std::map<std::string, std::string>> read_rows(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string name;
    while (std::getline(ss, name, ',')) names.push_back(name);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; std::getline(ss, cell, ','); ++i) row[names.at(i)] = cell;
    rows.push_back(row);
  }
  return rows;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(TeleopDelay, WithNoDelayEveryChannelInsertsTheNeedle) {
  const fs::path out = temp("teleop_delay");
  TeleopDelayOptions o;
  o.config.out = out;
  o.delays_ms = {0.0};
  o.plan.penetrations = 1;
  std::ostringstream text, err;
  ASSERT_EQ(run_teleop_delay(o, text, err), 0) << err.str();
  const auto rows = read_rows(out / kTeleopDelayCsv);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    SCOPED_TRACE(r.at("channel"));
    EXPECT_EQ(r.at("stable"), "1");
    EXPECT_LT(std::stod(r.at("max_energy_generated_J")), 0.01);
    EXPECT_LT(std::stod(r.at("saturated_fraction")), 0.01);
    // the skin is punctured and the wax reached, as on one machine (24.8 mm)
    EXPECT_GT(std::stod(r.at("deepest_m")), 0.020);
    EXPECT_LT(std::stod(r.at("rms_position_error_m")), 0.003);
  }
  EXPECT_TRUE(fs::file_size(out / kTeleopDelayPlot) > 10000);
}

TEST(TeleopDelay, DirectCouplingGoesUnstableThroughTheDelayAndTheTdpaHolds) {
  // 50 ms each way: the coupling spring pulls on where the hand was 100 ms
  // ago; the lateral move to the second site sets it swinging
  const fs::path out = temp("teleop_delay_50");
  TeleopDelayOptions o;
  o.config.out = out;
  o.delays_ms = {50.0};
  o.channels = {engine::ChannelKind::kDirect, engine::ChannelKind::kTdpa};
  o.plan.penetrations = 2;
  std::ostringstream text, err;
  ASSERT_EQ(run_teleop_delay(o, text, err), 0) << err.str();
  const auto rows = read_rows(out / kTeleopDelayCsv);
  ASSERT_EQ(rows.size(), 2u);
  const auto& direct = rows[0];
  const auto& tdpa = rows[1];
  EXPECT_EQ(direct.at("stable"), "0");
  EXPECT_GT(std::stod(direct.at("max_energy_generated_J")), 0.5);
  EXPECT_GT(std::stod(direct.at("saturated_fraction")), 0.05);
  EXPECT_NE(text.str().find("      NO "), std::string::npos) << text.str();
  EXPECT_EQ(tdpa.at("stable"), "1");
  EXPECT_LT(std::stod(tdpa.at("max_energy_generated_J")), 0.01);
  EXPECT_EQ(std::stod(tdpa.at("saturated_fraction")), 0.0);
  EXPECT_GT(std::stod(tdpa.at("deepest_m")), 0.020);
}

TEST(TeleopDelay, AnImpairedLinkLosesWhatItSaysAndTheTdpaStillHolds) {
  const fs::path out = temp("teleop_delay_impaired");
  TeleopDelayOptions o;
  o.config.out = out;
  o.delays_ms = {20.0};
  o.channels = {engine::ChannelKind::kTdpa, engine::ChannelKind::kWave};
  o.plan.penetrations = 1;
  o.impairment.jitter_s = 0.003;
  o.impairment.loss = 0.05;
  o.impairment.loss_burst = 3.0;
  o.impairment.reorder = 0.01;
  std::ostringstream text, err;
  ASSERT_EQ(run_teleop_delay(o, text, err), 0) << err.str();
  // the same runs again: the same rows, to the byte (every packet's fate is drawn from the seed)
  const fs::path again = temp("teleop_delay_impaired_again");
  o.config.out = again;
  std::ostringstream text2, err2;
  ASSERT_EQ(run_teleop_delay(o, text2, err2), 0) << err2.str();
  EXPECT_EQ(slurp(out / kTeleopDelayCsv), slurp(again / kTeleopDelayCsv));
  EXPECT_NE(text.str().find("jitter 3 ms (exponential), loss 5 % (bursts of 3), reorder 1 % by 5 ms"),
            std::string::npos)
      << text.str();
  for (const auto& r : read_rows(out / kTeleopDelayCsv)) {
    SCOPED_TRACE(r.at("channel"));
    EXPECT_EQ(r.at("stable"), "1");
    // about 5 % of the 1 kHz samples each way, seen by the master (the slave's) and then some reordered
    const double seconds = scenes::needle_plan_seconds(o.plan);
    EXPECT_GT(std::stod(r.at("lost")), 0.02 * 1000 * seconds);
    EXPECT_LT(std::stod(r.at("lost")), 0.10 * 1000 * seconds);
  }
}

// a --remote run whose real link lost far more than asked, or went down, is marked (a busy machine's)
TEST(TeleopDelay, ARunWhoseRealLinkLostMoreThanAskedIsMarked) {
  TeleopRun r;
  r.received = 12000;
  EXPECT_TRUE(link_as_asked(r, 0.0, 1.0));
  r.lost = 3;  // a few, on a quiet machine
  EXPECT_TRUE(link_as_asked(r, 0.0, 1.0));
  r.lost = 3846;  // a third of them, on a loaded one
  EXPECT_FALSE(link_as_asked(r, 0.0, 1.0));
  EXPECT_FALSE(link_as_asked(r, 0.05, 3.0));
  r.lost = 620;  // 5 % asked, in bursts of 3: about what was asked
  EXPECT_TRUE(link_as_asked(r, 0.05, 3.0));
  EXPECT_FALSE(link_as_asked(r, 0.0, 1.0));
  r.lost = 0;
  r.link_drops = 1;  // down once past its deadline: never asked for
  EXPECT_FALSE(link_as_asked(r, 0.05, 3.0));
}

TEST(TeleopDelay, BadInputIsExitCodeTwoWithTheReason) {
  TeleopDelayOptions o;
  o.config.out = temp("teleop_delay_bad");
  auto fails = [&](const TeleopDelayOptions& bad, const char* says) {
    std::ostringstream text, err;
    EXPECT_EQ(run_teleop_delay(bad, text, err), 2);
    EXPECT_NE(err.str().find(says), std::string::npos) << err.str();
  };
  TeleopDelayOptions a = o;
  a.delays_ms = {-5.0};
  fails(a, "--delays must be 0 to 1000");
  TeleopDelayOptions b = o;
  b.channels.clear();
  fails(b, "one channel");
  TeleopDelayOptions c = o;
  c.impairment.loss = 2.0;
  fails(c, "--loss must be 0 to 0.9");
  TeleopDelayOptions d = o;
  d.scheme = "loose";
  fails(d, "--scheme must be uncoupled or coupled");
  // --remote: a slave that cannot start, and one that ends before it answers, are named with where to look
  TeleopDelayOptions e = o;
  e.channels = {engine::ChannelKind::kTdpa};
  e.remote = true;
  e.delays_ms = {0.0};
  e.domain = 1 + getpid() % 200;
  e.program = o.config.out / "no-such-falconry";
  fails(e, "cannot run the slave's program ");
  e.program = "/bin/false";
  fails(e, "the slave exited 1 before it answered; its output is in ");
  // a run's log where a folder is, the last run's too: refused with the reason before the first
  // run (were it found when that run starts, /bin/false's run would fail first, as above)
  e.delays_ms = {0.0, 5.0};
  std::filesystem::create_directories(o.config.out / "teleop_slave_tdpa_5ms.log");
  fails(e, "teleop_slave_tdpa_5ms.log' is there and is not a file; move it or choose another --out");
  std::filesystem::remove(o.config.out / "teleop_slave_tdpa_5ms.log");
  // and a run's session rows where a folder is (the runs here would take seconds each)
  TeleopDelayOptions f = o;
  f.channels = {engine::ChannelKind::kDirect, engine::ChannelKind::kTdpa};
  f.delays_ms = {0.0, 20.0};
  f.session_csv = true;
  std::filesystem::create_directories(o.config.out / "session_tdpa_20ms.csv");
  fails(f, "session_tdpa_20ms.csv' is there and is not a file; move it or choose another --out");
  std::filesystem::remove(o.config.out / "session_tdpa_20ms.csv");
  // the table a link to nowhere: found before the runs, not when their rows are written
  std::filesystem::create_symlink("/nonexistent-folder/teleop_delay.csv", o.config.out / kTeleopDelayCsv);
  fails(f, "teleop_delay.csv' is a link to '/nonexistent-folder/teleop_delay.csv', whose folder is not there");
  std::filesystem::remove(o.config.out / kTeleopDelayCsv);
}

}  // namespace
}  // namespace falconry::app
