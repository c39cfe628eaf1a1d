// Where an end's Cyclone configuration comes from: CYCLONEDDS_URI, then the
// --dds-config file, then --loopback's (or --peer's) settings, each later one
// amending the earlier, so a user's own settings hold beside --loopback.
#include "engine/net/dds_link.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/temp_path.hpp"

namespace {

namespace fs = std::filesystem;
using falconry::engine::net::DdsEndpoint;
using falconry::engine::net::DdsOptions;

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

}  // namespace
