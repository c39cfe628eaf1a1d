// The falconry executable, run as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

extern char** environ;

namespace {

using ::testing::HasSubstr;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args, const std::string& stdin_text = "") {
  std::string command = std::string(FALCONRY_BINARY) + " " + args + " 2>&1";
  std::filesystem::path input;
  if (!stdin_text.empty()) {
    input = std::filesystem::temp_directory_path() / (std::string("falconry_cli_stdin_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(input) << stdin_text;
    command += " < " + input.string();
  }
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class Cli : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / (std::string("falconry_cli_test_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

TEST_F(Cli, UnknownFlagIsExitTwoWithHelpPointer) {
  const Result r = run("--frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--frobnicate"));
  EXPECT_THAT(r.output, HasSubstr("falconry --help"));
}

TEST_F(Cli, OutOfRangeRateIsExitTwo) {
  const Result r = run("--rate 100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--rate"));
}

TEST_F(Cli, NeedleExperimentFlagsAreChecked) {
  Result r = run("experiment needle --scheme sideways --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--scheme"));
  r = run("experiment needle --penetrations 0 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--penetrations"));
  r = run("experiment needle --duration 5 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("drop --duration"));
  EXPECT_FALSE(std::filesystem::exists(dir / "needle.csv"));
  r = run("experiment needle --penetrations 1 --scheme coupled --out " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("coupled scheme"));
  EXPECT_TRUE(std::filesystem::exists(dir / "needle.csv"));
}

TEST_F(Cli, MissingFirmwareForARealFalconIsExitTwoAndSaysWhereToGetIt) {
  const Result r = run("--device falcon --firmware " + (dir / "nvent_firmware.bin").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("does not exist"));
  EXPECT_THAT(r.output, HasSubstr("libnifalcon"));
}

TEST_F(Cli, BrokenConfigurationIsExitTwo) {
  std::ofstream(dir / "bad.toml") << "[loop]\nrate_hz = = 3\n";
  const Result r = run("--config " + (dir / "bad.toml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("bad.toml"));
  EXPECT_THAT(r.output, HasSubstr("line 2"));
}

TEST_F(Cli, EmulatedRunOnTheSimulatedClockWritesEveryTick) {
  const Result r = run("run --device emulated --clock simulated --duration 2 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("3 of 3 axes homed"));
  EXPECT_THAT(r.output, HasSubstr("2000 ticks"));
  EXPECT_THAT(r.output, HasSubstr("1000.0 Hz achieved"));
  std::ifstream csv(dir / "falcon_run.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("t_s,tool_x_m,tool_y_m,tool_z_m"));
  int rows = 0, with_force = 0;
  while (std::getline(csv, line)) {
    ++rows;
    // fx_N is the 8th column
    std::size_t at = 0;
    for (int c = 0; c < 7; ++c) at = line.find(',', at) + 1;
    if (std::stod(line.substr(at)) > 1.0) ++with_force;
  }
  EXPECT_EQ(rows, 2000);
  EXPECT_GT(with_force, 100) << "the scripted hand reaches the wall";
  EXPECT_GT(std::filesystem::file_size(dir / "falcon_run.png"), 10000u);
}

// a run longer than the recorder's ring holds (32 s at 1 kHz) on the simulated
// clock: the loop waits for the writer, so every row is kept
TEST_F(Cli, ASimulatedRunLongerThanTheRecordersRingKeepsEveryRow) {
  const Result r = run("run --device emulated --clock simulated --duration 45 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream csv(dir / "falcon_run.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 45000);
}

TEST_F(Cli, WhatACommandDoesNotUseIsRefusedNotIgnored) {
  for (const std::string& args : {std::string("--headless --duration 5 --frames 3"), std::string("--rate nan"),
                                  std::string("run --scene needle --duration 1"),
                                  std::string("experiment ball-beam --penetrations 3"),
                                  std::string("--headless --screenshot x.png --frames 3"),
                                  std::string("--config /dev/null params"), std::string("--config / kin")}) {
    const Result r = run(args + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << args << '\n' << r.output;
    EXPECT_THAT(r.output, HasSubstr("falconry: ")) << args;
  }
}

TEST_F(Cli, KinAnswersALineWithBadBytesAndTheNextOne) {
  const Result r = run("kin", "{\"device\":\"f\xff\"}\n{\"device\":\"falcon\",\"encoders\":[0,0,0]}\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("\"error\""));
  EXPECT_THAT(r.output, HasSubstr("\"converged\":true"));
  EXPECT_THAT(r.output, HasSubstr("1 lines got an error answer"));
}

// Ctrl-C in the middle of a real-time run stops the loop, zeroes the force and
// still writes everything recorded so far.
TEST_F(Cli, InterruptedRunKeepsItsData) {
  const std::string out = (dir / "out").string();
  const std::string log = (dir / "log.txt").string();
  char* argv[] = {const_cast<char*>(FALCONRY_BINARY), const_cast<char*>("run"), const_cast<char*>("--device"), const_cast<char*>("emulated"),
                  const_cast<char*>("--duration"),   const_cast<char*>("60"),       const_cast<char*>("--out"),
                  const_cast<char*>(out.c_str()),   nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, FALCONRY_BINARY, &actions, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // wait until the loop runs (homing done), then a second more
  for (int i = 0; i < 100; ++i) {
    std::ifstream l(log);
    std::string text((std::istreambuf_iterator<char>(l)), {});
    if (text.find("running:") != std::string::npos) break;
    usleep(50'000);
  }
  usleep(1'000'000);
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream csv(dir / "out" / "falcon_run.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_GT(rows, 500) << "about a second of 1 kHz ticks";
  EXPECT_LT(rows, 20000) << "stopped long before the 60 s";
}

// This machine (and CI) has no Falcon: the listing says so and how to check.
TEST_F(Cli, DevicesWithoutAFalconSaysWhatToCheck) {
  const Result r = run("devices");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no Falcon connected (looked for USB 0403:cb48)"));
}

TEST_F(Cli, KinAnswersLineByLine) {
  const Result r = run("kin", "{\"device\":\"falcon\",\"encoders\":[0,0,0]}\nbad\n");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("\"converged\":true"));
  EXPECT_THAT(r.output, HasSubstr("{\"error\":"));
}

}  // namespace
