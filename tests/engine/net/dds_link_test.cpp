// Where an end's Cyclone configuration comes from: CYCLONEDDS_URI, then the
// --dds-config file, then --loopback's (or --peer's) settings, each later one
// amending the earlier, so a user's own settings hold beside --loopback.
#include "engine/net/dds_link.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/temp_path.hpp"

namespace {

namespace fs = std::filesystem;
using falconry::engine::net::DdsEndpoint;
using falconry::engine::net::DdsOptions;
using falconry::engine::MasterPacket;
using Clock = std::chrono::steady_clock;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// a configuration that only traces Cyclone's settings to `trace`
std::string tracing_xml(const fs::path& trace) {
  return "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Tracing><Verbosity>config</Verbosity>"
         "<OutputFile>" +
         trace.string() + "</OutputFile></Tracing></Domain></CycloneDDS>";
}

class DdsConfiguration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = falconry::testing::temp("dds_configuration");
    fs::create_directories(dir_);
  }
  void TearDown() override {
    unsetenv("CYCLONEDDS_URI");
    fs::remove_all(dir_);
  }
  // an end on the loopback interface in a domain no other test here uses
  std::unique_ptr<DdsEndpoint> open(int offset, const std::string& config_file = {}) {
    DdsOptions o;
    o.domain = 150 + (getpid() % 40) * 2 + offset;
    o.loopback = true;
    o.topic_namespace = "config_test";
    o.config_file = config_file;
    std::string error;
    auto e = DdsEndpoint::open(DdsEndpoint::Role::kSlave, o, error);
    EXPECT_TRUE(e) << error;
    return e;
  }
  fs::path dir_;
};

TEST_F(DdsConfiguration, CycloneDdsUriStillHoldsBesideLoopback) {
  const fs::path trace = dir_ / "from_uri.log";
  setenv("CYCLONEDDS_URI", tracing_xml(trace).c_str(), 1);
  auto end = open(0);
  ASSERT_TRUE(end);
  end.reset();  // the trace is whole once the domain has gone
  const std::string t = slurp(trace);
  ASSERT_FALSE(t.empty()) << "CYCLONEDDS_URI's tracing was not applied";
  // and --loopback's interface amended it
  EXPECT_NE(t.find("NetworkInterface[@name]: lo"), std::string::npos) << t.substr(0, 2000);
}

TEST_F(DdsConfiguration, ADdsConfigFileAndLoopbackBothApply) {
  const fs::path trace = dir_ / "from_file.log", file = dir_ / "cyclone.xml";
  std::ofstream(file) << tracing_xml(trace);
  auto end = open(1, file.string());
  ASSERT_TRUE(end);
  end.reset();
  const std::string t = slurp(trace);
  ASSERT_FALSE(t.empty()) << "the --dds-config file's tracing was not applied";
  EXPECT_NE(t.find("NetworkInterface[@name]: lo"), std::string::npos) << t.substr(0, 2000);
  EXPECT_NE(t.find("AllowMulticast"), std::string::npos);
}

// Falconry's writer linger (200 ms: an end whose peer was killed outright
// stopped a second later per reliable writer) comes first, so a user's own holds
TEST_F(DdsConfiguration, TheWriterLingerIsFalconrysUnlessTheUserSetsIt) {
  const fs::path ours = dir_ / "ours.log", theirs = dir_ / "theirs.log";
  setenv("CYCLONEDDS_URI", tracing_xml(ours).c_str(), 1);
  auto end = open(2);
  ASSERT_TRUE(end);
  end.reset();
  EXPECT_NE(slurp(ours).find("WriterLingerDuration/#text: 200 ms"), std::string::npos) << slurp(ours).substr(0, 2000);
  std::string xml = tracing_xml(theirs);
  xml.insert(xml.find("<Tracing>"), "<Internal><WriterLingerDuration>3s</WriterLingerDuration></Internal>");
  setenv("CYCLONEDDS_URI", xml.c_str(), 1);
  end = open(3);
  ASSERT_TRUE(end);
  end.reset();
  const std::string t = slurp(theirs);
  EXPECT_NE(t.find("WriterLingerDuration/#text: 3 s"), std::string::npos) << t.substr(0, 2000);
  EXPECT_EQ(t.find("WriterLingerDuration/#text: 200 ms"), std::string::npos) << "the user's setting is the one taken";
}

// A writer told the loop's period waits for each tick's packet on a timer and
// a spin, and is woken only off that beat: every packet arrives, on the beat,
// after a pause, at half the pace, and in a burst
TEST(DdsWriter, EveryPacketArrivesOnTheBeatAndOffIt) {
  DdsOptions o;
  o.domain = 150 + (getpid() % 40) * 2 + 2;  // its namespace keeps it apart from a neighbour in the domain
  o.loopback = true;
  o.topic_namespace = "writer_beat_test";
  o.tick_period = std::chrono::milliseconds(1);
  std::string error;
  auto master = DdsEndpoint::open(DdsEndpoint::Role::kMaster, o, error);
  ASSERT_TRUE(master) << error;
  auto slave = DdsEndpoint::open(DdsEndpoint::Role::kSlave, o, error);
  ASSERT_TRUE(slave) << error;
  for (int i = 0; i < 1000 && master->status().matched == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(master->status().matched, 0u) << "the two ends never found each other";
  std::uint64_t seq = 0;
  std::vector<std::uint64_t> got;
  auto send = [&] {
    MasterPacket p;
    p.stamp.seq = ++seq;
    master->send(p);
  };
  auto drain = [&] {
    MasterPacket in;
    while (slave->take(in)) got.push_back(in.stamp.seq);
  };
  // what has come by `until` (or once `want` have)
  auto take_until = [&](Clock::time_point until, std::size_t want) {
    while (Clock::now() < until && got.size() < want) {
      slave->wait(std::chrono::milliseconds(1));
      drain();
    }
  };
  // on the beat: 300 ticks at 1 kHz
  auto next = Clock::now();
  for (int k = 0; k < 300; ++k) {
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
    send();
    drain();  // whatever has come, without waiting
  }
  take_until(Clock::now() + std::chrono::seconds(2), 300);
  ASSERT_EQ(got.size(), 300u) << "on the beat";
  // after a pause (the writer has given up its beat and sleeps): one packet
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  send();
  take_until(Clock::now() + std::chrono::seconds(2), 301);
  ASSERT_EQ(got.size(), 301u) << "a packet after a pause never came";
  // at half the pace (every other beat misses), then ten at once
  for (int k = 0; k < 50; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    send();
  }
  take_until(Clock::now() + std::chrono::seconds(2), 351);
  ASSERT_EQ(got.size(), 351u) << "at half the pace";
  for (int k = 0; k < 10; ++k) send();
  take_until(Clock::now() + std::chrono::seconds(2), 361);
  ASSERT_EQ(got.size(), 361u) << "a burst";
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], i + 1) << "in the order sent";
  EXPECT_EQ(master->status().queue_dropped, 0u);
}

}  // namespace
