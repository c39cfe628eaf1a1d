// Headless runs write frames and the run's data, and refuse bad input with
// exit code 2.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/headless_command.hpp"
#include "tests/support/session.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;
using testing::run_for;
using testing::run_until;
using testing::simulated;
using testing::temp;

TEST(Headless, WritesFramesWithTheSceneAndThePanelAndTheRunsCsv) {
  HeadlessOptions o;
  o.config.out = temp("headless");
  fs::remove_all(o.config.out);
  o.device = "emulated";
  o.frames = 6;
  std::ostringstream out, err;
  ASSERT_EQ(run_headless(o, out, err), 0) << err.str();
  for (int k = 0; k < 6; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", k);
    EXPECT_TRUE(fs::exists(o.config.out / name)) << name;
  }
  std::ifstream csv(o.config.out / "wall_run.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_NEAR(rows, 200, 2) << "6 frames at 30 frames/s: 0.2 s of 1 kHz ticks";
  EXPECT_NE(out.str().find("OpenGL"), std::string::npos);
  fs::remove_all(o.config.out);
}

TEST(Headless, BadInputIsExitCodeTwoWithAReason) {
  HeadlessOptions o;
  o.config.out = temp("headless_bad");
  std::ostringstream out, err;
  o.frames = 0;
  EXPECT_EQ(run_headless(o, out, err), 2);
  EXPECT_NE(err.str().find("--frames"), std::string::npos);
  o.frames = 3;
  o.device = "falcon-typo";
  EXPECT_EQ(run_headless(o, out, err), 2);
  EXPECT_NE(err.str().find("the devices are"), std::string::npos);
  // a real Falcon: without one plugged in that is said first; with one, its
  // missing firmware file
  o.device = "falcon";
  o.config.firmware = "/nonexistent/falcon_firmware.bin";
  EXPECT_EQ(run_headless(o, out, err), 2);
  EXPECT_TRUE(err.str().find("no Falcon found") != std::string::npos ||
              err.str().find("falcon_firmware.bin") != std::string::npos)
      << err.str();
  fs::remove_all(o.config.out);
}

}  // namespace
}  // namespace falconry::app
