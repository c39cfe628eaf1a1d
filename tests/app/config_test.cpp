#include "app/config.hpp"
#include "core/text.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <tuple>

#include "scenes/registry.hpp"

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
  // the message of a file that must be refused (empty when it was not)
  std::string refusal(const std::string& text, Config& c) {
    const Status s = load_config(file(text), c);
    EXPECT_FALSE(s) << text;
    return s ? std::string() : s.message();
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
                               "[wall]\nstiffness_N_m = 1500.5\n[safety]\nramp_s = 0.25\n"
                               "[ball-beam.feel]\nmode = \"analytic\"\n"),
                          c));
  EXPECT_EQ(c.firmware, dir / "fw/nvent_firmware.bin");
  EXPECT_EQ(c.rate_hz, 2000.0);
  EXPECT_EQ(c.limits.ramp, std::chrono::milliseconds(250));
  // a scene's table overrides its settings file, key for key
  for (const auto& [scene, key, value] : {std::tuple{"wall", "stiffness_N_m", 1500.5},
                                          std::tuple{"ball-beam", "feel.mode", 1.0}}) {
    const scenes::SceneKind* kind = scenes::find_scene(scene);
    ASSERT_NE(kind, nullptr);
    auto settings = kind->defaults();
    ASSERT_TRUE(load_scene_settings(*kind, c, *settings));
    EXPECT_EQ(settings->get(*settings->find(key)), value) << scene << " " << key;
  }
}

TEST_F(ConfigTest, TheDeviceTimeoutIsReadInMillisecondsAndBounded) {
  Config c;
  ASSERT_TRUE(load_config(file("[loop]\ndevice_timeout_ms = 1500\n"), c));
  EXPECT_EQ(c.device_timeout, std::chrono::milliseconds(1500));
  const Status low = load_config(file("[loop]\ndevice_timeout_ms = 1\n"), c);
  ASSERT_FALSE(low);
  EXPECT_NE(low.message().find("device_timeout_ms"), std::string::npos) << low.message();
  EXPECT_EQ(c.device_timeout, std::chrono::milliseconds(1500)) << "a refused file changes nothing";
}

TEST_F(ConfigTest, TheShippedExampleHoldsTheDefaults) {
  Config c;
  ASSERT_TRUE(load_config(std::filesystem::path(FALCONRY_SOURCE_DIR) / "assets/config/falconry.toml", c));
  const Config d;
  EXPECT_EQ(c.rate_hz, d.rate_hz);
  EXPECT_EQ(c.haptic_cpu, d.haptic_cpu);
  EXPECT_EQ(c.device_timeout, d.device_timeout);
  EXPECT_EQ(c.duration_s, d.duration_s);
  EXPECT_EQ(c.out, d.out);
  EXPECT_EQ(c.limits.max_force_N, d.limits.max_force_N);
  EXPECT_EQ(c.limits.max_torque_Nm, d.limits.max_torque_Nm);
  EXPECT_EQ(c.limits.ramp, d.limits.ramp);
  EXPECT_TRUE(c.scene_overrides.empty());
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

  const Status scene_range = load_config(file("[ball-beam.feel]\ntorque_gain = 9.0\n"), c);
  ASSERT_FALSE(scene_range);
  EXPECT_THAT(scene_range.message(), HasSubstr("ball-beam.feel.torque_gain"));
  const Status scene_key = load_config(file("[needle.teleoperation]\nschem = \"coupled\"\n"), c);
  ASSERT_FALSE(scene_key);
  EXPECT_THAT(scene_key.message(), HasSubstr("unknown key 'needle.teleoperation.schem'"));
  const Status scene_check = load_config(file("[needle.phantom]\ncentre_x_m = 0.6\nsurface_z_m = 0.05\n"), c);
  ASSERT_FALSE(scene_check);
  EXPECT_THAT(scene_check.message(), HasSubstr("cannot reach"));
  const Status dotted = load_config(file("\"safety.max_force_N\" = 2.0\n"), c);
  ASSERT_FALSE(dotted);
  EXPECT_THAT(dotted.message(), HasSubstr("write it as [safety] max_force_N = ..."));
  const Status table = load_config(file("[ball_beam.feel]\ntorque_gain = 1.0\n"), c);
  ASSERT_FALSE(table);
  EXPECT_THAT(table.message(), HasSubstr("unknown table or key 'ball_beam'"));
  EXPECT_THAT(table.message(), HasSubstr("[ball-beam]"));
  const Status huge = load_config(file("[safety]\nramp_s = 9007199254740993\n"), c);
  ASSERT_FALSE(huge);
  EXPECT_THAT(huge.message(), HasSubstr("too large to be exact"));
  const Status folder = load_config(dir, c);
  ASSERT_FALSE(folder);
  EXPECT_THAT(folder.message(), HasSubstr("is not a file"));
  const Status empty_choice = load_config(file("[needle.teleoperation]\nscheme = \"\"\n"), c);
  ASSERT_FALSE(empty_choice);
  EXPECT_THAT(empty_choice.message(), HasSubstr("teleoperation.scheme must be"));
  EXPECT_TRUE(c.scene_overrides.empty()) << "a failed load changes nothing";

  const Status missing = load_config(dir / "nope.toml", c);
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.message(), HasSubstr("does not exist"));
}

// what is not a readable configuration file of a sensible size is refused
// with the reason, and a blank output folder as --out refuses one
TEST_F(ConfigTest, UnreachableHugeOrBlankIsRefusedWithTheReason) {
  Config c;
  const auto loop = dir / "loop.toml";
  std::filesystem::create_symlink(loop, loop);
  const Status looped = load_config(loop, c);
  ASSERT_FALSE(looped);
  EXPECT_THAT(looped.message(), HasSubstr("cannot be reached: Too many levels of symbolic links"));
  EXPECT_THAT(refusal("# " + std::string(2u << 20, 'x') + "\n", c),
              HasSubstr("a configuration file is at most 1048576 bytes"));
  EXPECT_THAT(refusal("[run]\nout = \"q\\u0000z\"\n", c),
              HasSubstr("run.out = \"q\\u0000z\" holds a control character"));
  EXPECT_THAT(refusal("[run]\nout = \"  \"\n", c), HasSubstr("run.out needs a path"));
  // a serial number is quoted in messages and matched against USB: a C0 or a
  // C1 control character (U+009B, a terminal's CSI) in one is refused, escaped
  EXPECT_THAT(refusal("[falcon]\nserial = \"A\\u001B[2J\"\n", c),
              HasSubstr("falcon.serial = \"A\\u001B[2J\" holds a control character"));
  EXPECT_THAT(refusal("[wrist]\nserial = \"W\\u009B2J\"\n", c),
              HasSubstr("wrist.serial = \"W\\u009B2J\" holds a control character"));
  EXPECT_THAT(refusal("[falcon]\nserial_2 = \"\\u0085\"\n", c), HasSubstr("falcon.serial_2 = \"\\u0085\""));
  EXPECT_EQ(c.serial, Config{}.serial);
  // an empty table of no known name is refused (it had no key to be found by);
  // an empty known one is none
  EXPECT_THAT(refusal("[wall.bogus]\n", c), HasSubstr("wall.bogus"));
  EXPECT_THAT(refusal("[loop]\nfoo = {}\n", c), HasSubstr("loop.foo"));
  EXPECT_TRUE(load_config(file("[wall]\n[loop]\n[safety]\n"), c));
  // a key of 40 000 dotted parts (80 kB, under the size cap) overflowed the
  // TOML reader's stack: refused by its line, as a key or as a table
  std::string deep;
  for (int i = 0; i < 40000; ++i) deep += "a.";
  EXPECT_THAT(refusal("# deep\n" + deep + "b = 1\n", c), HasSubstr("line 2: a key of 40001 dotted parts"));
  EXPECT_THAT(refusal("[" + deep + "b]\n", c), HasSubstr("line 1: a key of 40001 dotted parts"));
  // numbers in an array, across lines, are not a key's parts
  EXPECT_THAT(refusal("[falcon]\nkey = [0.1, 0.2,\n 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8]\n", c),
              ::testing::Not(HasSubstr("dotted parts")));
  // a long unknown key is quoted in part, and counted
  const std::string long_key = refusal("[falcon]\n" + std::string(5000, 'k') + " = 1\n", c);
  EXPECT_LT(long_key.size(), 500u);  // 200 bytes of the key, and the message round it
  EXPECT_THAT(long_key, HasSubstr("... (4807 bytes more)"));
  EXPECT_EQ(c.out, Config{}.out) << "nothing changed";
}

// what a file says is quoted back escaped: a NUL or an escape character in a
// key or a name would otherwise reach the terminal raw (the fuzzer found a
// preset's scene name quoted with its NUL)
TEST_F(ConfigTest, AControlCharacterFromTheFileIsQuotedEscaped) {
  Config c;
  struct Case {
    std::string text, quoted;
  };
  for (const Case& k : {Case{"[falcon]\n\"fw\\u001b[31m\" = 1\n", "unknown key 'falcon.fw\\u001B[31m'"},
                        Case{"\"x\\u0000y\" = 1\n", "'x\\u0000y'"},
                        Case{"[needle.teleoperation]\nscheme = \"a\\u0007\"\n", "(got \"a\\u0007\")"},
                        // toml++'s own words quote the character it stopped at
                        Case{"[safety]\nmax_torque_Nm = tru\x1b\n", "line 2"}}) {
    const std::string message = refusal(k.text, c);
    EXPECT_THAT(message, HasSubstr(k.quoted));
    EXPECT_FALSE(has_control_character(message)) << message;
  }
}

}  // namespace
}  // namespace falconry::app
