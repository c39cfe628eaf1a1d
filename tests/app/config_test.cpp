#include "app/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace falconry::app {
namespace {

using ::testing::HasSubstr;

class ConfigTest : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / (std::string("falconry_config_test_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path file(const std::string& text) {
    const auto p = dir / "c.toml";
    std::ofstream(p) << text;
    return p;
  }
};

TEST_F(ConfigTest, TheShippedExampleLoads) {
  Config c;
  const Status s = load_config(std::filesystem::path(FALCONRY_SOURCE_DIR) / "assets/config/falconry.toml", c);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(c.rate_hz, 1000.0);
  EXPECT_TRUE(c.firmware.empty());
}

TEST_F(ConfigTest, ValuesOverrideDefaultsAndFirmwareIsRelativeToTheFile) {
  Config c;
  ASSERT_TRUE(load_config(file("[falcon]\nfirmware = \"fw/nvent_firmware.bin\"\n[loop]\nrate_hz = 2000\n"
                               "[wall]\nstiffness_N_m = 1500.5\n[safety]\nramp_s = 0.25\n"),
                          c));
  EXPECT_EQ(c.firmware, dir / "fw/nvent_firmware.bin");
  EXPECT_EQ(c.rate_hz, 2000.0);
  EXPECT_EQ(c.wall.stiffness_N_m, 1500.5);
  EXPECT_EQ(c.limits.ramp, std::chrono::milliseconds(250));
}

TEST_F(ConfigTest, BrokenFilesSayWhereAndLoseNothing) {
  Config c;
  c.rate_hz = 1234;
  const Status syntax = load_config(file("[loop\nrate_hz = 1000\n"), c);
  ASSERT_FALSE(syntax);
  EXPECT_THAT(syntax.message(), HasSubstr("line 1"));
  EXPECT_EQ(c.rate_hz, 1234) << "a failed load changes nothing";

  const Status unknown = load_config(file("[falcon]\nfirmwar = \"x\"\n"), c);
  ASSERT_FALSE(unknown);
  EXPECT_THAT(unknown.message(), HasSubstr("unknown key 'falcon.firmwar'"));

  const Status type = load_config(file("[loop]\nrate_hz = \"fast\"\n"), c);
  ASSERT_FALSE(type);
  EXPECT_THAT(type.message(), HasSubstr("loop.rate_hz must be a number"));

  const Status range = load_config(file("[loop]\nrate_hz = 100\n"), c);
  ASSERT_FALSE(range);
  EXPECT_THAT(range.message(), HasSubstr("outside"));

  const Status missing = load_config(dir / "nope.toml", c);
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.message(), HasSubstr("does not exist"));
}

}  // namespace
}  // namespace falconry::app
