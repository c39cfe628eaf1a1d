// The falconry executable, run as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/spawn.hpp"

extern char** environ;

namespace {

using ::testing::HasSubstr;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// a shell command's output (stdout and stderr) and exit code
Result run_shell(const std::string& command) {
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Result run(const std::string& args, const std::string& stdin_text = "") {
  std::string command = std::string(FALCONRY_BINARY) + " " + args + " 2>&1";
  std::filesystem::path input;
  if (!stdin_text.empty()) {
    input = std::filesystem::temp_directory_path() / (std::string("falconry_cli_stdin_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(input) << stdin_text;
    command += " < " + input.string();
  }
  return run_shell(command);
}

// the command run after `shell` (limits, traps) in the same shell
#if defined(__SANITIZE_THREAD__)
// ThreadSanitizer's runtime, under a file size limit, faults (SIGBUS) as the
// process starts, before any of Falconry runs: the tests that set one skip there
#define FALCONRY_SKIP_UNDER_A_FILE_SIZE_LIMIT() GTEST_SKIP() << "ThreadSanitizer does not start under ulimit -f"
#else
#define FALCONRY_SKIP_UNDER_A_FILE_SIZE_LIMIT() (void)0
#endif
Result run_limited(const std::string& shell, const std::string& args) {
  return run_shell(shell + " exec " + std::string(FALCONRY_BINARY) + " " + args + " 2>&1");
}

class Cli : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / (std::string("falconry_cli_test_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

// a word or a hex number where a decimal one goes is said as what it is
// (CLI11 took 0x10 for 16 s, and called "abc" out of range)
TEST_F(Cli, ANumberMustBeWrittenInDecimal) {
  for (const std::string& value : {std::string("0x10"), std::string("abc"), std::string("1.5s")}) {
    const Result r = run("run --device emulated --clock simulated --duration " + value + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << value << '\n' << r.output;
    EXPECT_THAT(r.output, HasSubstr("'" + value + "' is not a decimal number")) << value;
  }
  const Result rate = run("--rate 1e3x --headless --frames 1 --out " + dir.string());
  EXPECT_EQ(rate.exit_code, 2) << rate.output;
  EXPECT_THAT(rate.output, HasSubstr("is not a decimal number"));
  EXPECT_EQ(run("run --device emulated --clock simulated --duration 1e-1 --out " + dir.string()).exit_code, 0);
  // the link's impairments too (--delay-ms 0x10 was 16 ms)
  for (const std::string& flag : {std::string("teleop slave --delay-ms"), std::string("teleop master --loss"),
                                  std::string("experiment teleop-delay --jitter-ms")}) {
    const Result r = run(flag + " 0x10 --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << flag << '\n' << r.output;
    EXPECT_THAT(r.output, HasSubstr("'0x10' is not a decimal number")) << flag;
  }
}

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

// what a command would take and do nothing with is refused, with the reason
TEST_F(Cli, OptionsAnOperatorOrAClockDoesNotUseAreRefused) {
  struct Case {
    std::string args, says;
  };
  for (const Case& c : {Case{"experiment needle --operator still --penetrations 5", "a still hand makes none"},
                        Case{"experiment needle --operator still --same-site", "a still hand makes none"},
                        Case{"experiment ball-beam --spin 500", "--spin is for a real device"},
                        Case{"experiment ball-beam --haptic-cpu 1", "--haptic-cpu is for a real device"},
                        Case{"experiment ball-beam --serial ABC", "--serial is for a real device"},
                        Case{"run --device emulated --clock simulated --spin 100", "--spin is for the real clock"},
                        Case{"run --device emulated --clock simulated --serial ABC", "an emulated device has none"},
                        Case{"--rate 4000 experiment ball-beam --duration 100", "at most 75 s for an experiment at 4000 Hz"},
                        Case{"--serial \"$(printf 'A\\033B')\" run --device falcon", "control character"},
                        Case{"--hand firm demo zwidth", "as in 'falconry demo zwidth --hand firm'"},
                        Case{"--hand firm demo coupling", "the other demos bring their own operator"},
                        Case{"--list demo", "as in 'falconry demo --list'"},
                        Case{"--operator=still experiment ball-beam", "as in 'falconry experiment ball-beam --operator=still'"}}) {
    const Result r = run_shell(std::string("'") + FALCONRY_BINARY + "' " + c.args + " --out " + dir.string() + " 2>&1");
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.says)) << c.args;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("loop: "))) << c.args << ": before any run";
  }
}

// without the hardware that is what is said (a firmware file is no use
// without a Falcon); with a Falcon plugged in, where to get its firmware
TEST_F(Cli, ARealDeviceThatIsNotThereOrHasNoFirmwareIsExitTwoAndSaysWhatToDo) {
  const Result r = run("--device falcon --firmware " + (dir / "nvent_firmware.bin").string());
  EXPECT_EQ(r.exit_code, 2);
  if (r.output.find("no Falcon found") == std::string::npos) {
    EXPECT_THAT(r.output, HasSubstr("does not exist"));
    EXPECT_THAT(r.output, HasSubstr("libnifalcon"));
  }
  // a refused run leaves no output folder behind; without the hardware the
  // message says so first, and names the emulated device of the same kind
  for (const auto& [command, emulated] :
       {std::pair<std::string, std::string>{"run --device falcon", "emulated"},
        {"--headless --device dual-falcon", "emulated-dual-falcon"},
        {"experiment needle --operator human --device falcon-wrist", "emulated-falcon-wrist"}}) {
    const Result refused = run(command + " --out " + (dir / "never" / "out").string());
    EXPECT_EQ(refused.exit_code, 2) << command << '\n' << refused.output;
    if (refused.output.find("no Falcon found") != std::string::npos)
      EXPECT_THAT(refused.output, HasSubstr("(without the hardware: --device " + emulated + ")")) << command;
    else
      EXPECT_THAT(refused.output, HasSubstr("no firmware file was given")) << command << ": a Falcon is plugged in";
    EXPECT_FALSE(std::filesystem::exists(dir / "never")) << command;
  }
}


// the window's files are checked before it opens, and before it makes --out:
// a pipe where the UI map's temporary file goes would hang the first frame
TEST_F(Cli, TheWindowsFilesAreCheckedBeforeItOpensOrMakesAFolder) {
  ASSERT_EQ(mkfifo((dir / "map.txt.tmp").c_str(), 0600), 0);
  // a display named that nothing serves: the checks come before it is opened
  const std::string window = "DISPLAY=:9999 " + std::string(FALCONRY_BINARY) + " --out " + (dir / "never").string();
  const Result fifo = run_shell(window + " --ui-map " + (dir / "map.txt").string() + " 2>&1");
  EXPECT_EQ(fifo.exit_code, 2) << fifo.output;
  EXPECT_THAT(fifo.output, HasSubstr("map.txt.tmp' is there and is not a regular file"));
  const Result missing = run_shell(window + " --screenshot " + (dir / "no" / "s.png").string() + " 2>&1");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("is not there; make it first"));
  EXPECT_FALSE(std::filesystem::exists(dir / "never"));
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
  EXPECT_THAT(r.output, HasSubstr("s of simulated time: 1000.0 Hz (the simulated clock is not timed"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("compute p50"))) << "no zeros that read as measurements";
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
                                  std::string("--config /dev/null params"), std::string("--config / kin"),
                                  // what a command does not use is refused, not ignored
                                  std::string("--scene needle experiment ball-beam"),
                                  std::string("--clock real experiment ball-beam"), std::string("--duration 5 kin"),
                                  std::string("--rate 600 params"), std::string("--frames 3 devices"),
                                  // a CPU this machine does not have, before any device moves
                                  std::string("run --device emulated --haptic-cpu 1023"),
                                  // a headless run is on simulated time: nothing to spin for or pin
                                  std::string("--headless --frames 3 --spin 50"),
                                  std::string("--headless --frames 3 --haptic-cpu 0"),
                                  std::string("--clock simulated --headless --frames 3 --spin 50"),
                                  // a DDS domain for slaves there are none of, or for an experiment with no link
                                  std::string("experiment teleop-delay --domain 5"),
                                  std::string("experiment needle --remote"),
                                  std::string("experiment teleop-delay --remote --domain 0x10")}) {
    const Result r = run(args + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << args << '\n' << r.output;
    EXPECT_THAT(r.output, HasSubstr("falconry: ")) << args;
  }
}

// An option that only shapes another does nothing without it: refused, naming what to add
TEST_F(Cli, AnOptionThatShapesAnotherIsRefusedWhenTheOtherIsNotInUse) {
  for (const auto& [args, flag] :
       {std::pair{"experiment teleop-delay --reorder-ms 10", "--reorder-ms"},
        std::pair{"experiment teleop-delay --reorder 0 --reorder-ms 10", "--reorder-ms"},
        std::pair{"experiment teleop-delay --loss-burst 3", "--loss-burst"},
        std::pair{"experiment teleop-delay --channel direct,tdpa --wave-impedance 20", "--wave-impedance"},
        std::pair{"teleop slave --reorder-ms 10", "--reorder-ms"},
        std::pair{"teleop master --wave-impedance 20", "--wave-impedance"},
        std::pair{"teleop master --channel direct --loss-burst 2", "--loss-burst"}}) {
    const Result r = run(std::string(args) + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << args << '\n' << r.output;
    EXPECT_THAT(r.output, HasSubstr(std::string("falconry: ") + flag + " does nothing here")) << args;
    EXPECT_THAT(r.output, HasSubstr("or drop it")) << args;
  }
  // with the other in use, the option is read (and here refused for its value, not for being idle)
  for (const char* args : {"experiment teleop-delay --channel tdpa,wave --wave-impedance 300",
                           "experiment teleop-delay --reorder 0.1 --reorder-ms -5",
                           // a partner out of range is said as such, not as missing
                           "experiment teleop-delay --reorder -0.5 --reorder-ms 5",
                           "experiment teleop-delay --channel tdpa --wave-impedance 300",
                           "experiment teleop-delay --reorder-ms 99999", "teleop master --reorder-ms 99999",
                           "teleop master --channel wave --wave-impedance 300"}) {
    const Result r = run(std::string(args) + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << args << '\n' << r.output;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("does nothing here"))) << args << '\n' << r.output;
  }
}

TEST_F(Cli, KinAnswersALineWithBadBytesAndTheNextOne) {
  const Result r = run("kin", "{\"device\":\"f\xff\"}\n{\"device\":\"falcon\",\"encoders\":[0,0,0]}\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("\"error\""));
  EXPECT_THAT(r.output, HasSubstr("\"converged\":true"));
  EXPECT_THAT(r.output, HasSubstr("1 line got an error answer"));
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  return falconry::testing::spawn_falconry(args, log);
}

// a named pipe nobody reads among a run's files is refused before the
// device moves (a plot's was found after the whole run), and a flag's value that is the next flag is said, not made a folder
TEST_F(Cli, ANamedPipeInTheOutputFolderOrAFlagForAValueIsRefusedFirst) {
  std::filesystem::create_directories(dir / "out");
  ASSERT_EQ(mkfifo((dir / "out" / "falcon_run.png").c_str(), 0600), 0);
  const Result pipe = run("run --device emulated --clock simulated --duration 0.5 --out " + (dir / "out").string());
  EXPECT_EQ(pipe.exit_code, 2) << pipe.output;
  EXPECT_THAT(pipe.output, HasSubstr("falcon_run.png' is a named pipe that nothing reads"));
  EXPECT_THAT(pipe.output, ::testing::Not(HasSubstr("homed"))) << "before the device moves";
  const Result flag = run("run --device emulated --clock simulated --duration 0.1 --out --headless");
  EXPECT_EQ(flag.exit_code, 2) << flag.output;
  EXPECT_THAT(flag.output, HasSubstr("--out '--headless' looks like a flag"));
  EXPECT_FALSE(std::filesystem::exists("--headless"));
}

// a file size limit fails the CSV's write (EFBIG), said and counted; its
// signal, SIGXFSZ, no longer ends the run mid-row without a word
TEST_F(Cli, AFileSizeLimitIsAFailedWriteNotAKilledRun) {
  FALCONRY_SKIP_UNDER_A_FILE_SIZE_LIMIT();
  const Result r = run_limited("ulimit -f 50;", "run --device emulated --clock simulated --duration 2 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("failed (File too large): it holds the first "));
  EXPECT_THAT(r.output, HasSubstr("device left at zero force"));
}

// two runs into one folder would each say "wrote" over the other's files: the
// second is refused while the first runs, and takes the folder after it
TEST_F(Cli, ASecondRunIntoAFolderInUseIsRefused) {
  const auto log = dir / "first.log";
  const pid_t first = spawn({"run", "--device", "emulated", "--duration", "20", "--out", (dir / "out").string()}, log);
  ASSERT_GT(first, 0);
  for (int i = 0; i < 200 && read_text(log).find("homed") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const Result second = run("run --device emulated --clock simulated --duration 0.1 --out " + (dir / "out").string());
  kill(first, SIGINT);
  int status = 0;
  waitpid(first, &status, 0);
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_THAT(second.output, HasSubstr("another Falconry run is writing into"));
  EXPECT_THAT(read_text(log), HasSubstr("device left at zero force"));
  const Result after = run("run --device emulated --clock simulated --duration 0.1 --out " + (dir / "out").string());
  EXPECT_EQ(after.exit_code, 0) << after.output;
}

// polls (bounded) until `ready` holds
template <class F>
bool wait_for(F&& ready, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 20); ++i) {
    if (ready()) return true;
    usleep(50'000);
  }
  return false;
}

int lines_of(const std::filesystem::path& p) {
  const std::string t = read_text(p);
  return static_cast<int>(std::count(t.begin(), t.end(), '\n'));
}

// every line of a CSV whole: as many fields as the header, and a newline at the end
void expect_whole_lines(const std::filesystem::path& csv) {
  const std::string t = read_text(csv);
  ASSERT_FALSE(t.empty()) << csv;
  EXPECT_EQ(t.back(), '\n') << csv << ": a cut last line";
  std::istringstream lines(t);
  std::string line;
  std::getline(lines, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), fields) << csv << " line " << n + 1 << ": " << line;
  }
  EXPECT_GT(n, 300) << csv;
}

struct SignalCase {
  const char* name;
  std::vector<std::string> args;  // --out is added
  const char* growing;            // the file that grows while it runs
  std::vector<const char*> csvs;  // what it leaves, each with whole lines
  int sig;
};

// gtest names a case by its name, not its bytes
void PrintTo(const SignalCase& c, std::ostream* os) { *os << c.name; }

class Signals : public ::testing::TestWithParam<SignalCase> {};

// A signal in the middle of a real-time run, whichever command and whichever
// of SIGINT, SIGTERM and SIGHUP: the loop stops, the device is left at zero
// force and says so, and every row recorded so far is on disk as whole lines.
TEST_P(Signals, MidRunEveryCommandStopsAtZeroForceWithWholeLines) {
  const SignalCase& c = GetParam();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("falconry_signal_" + std::string(c.name) + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<std::string> args = c.args;
  args.insert(args.end(), {"--out", (dir / "out").string()});
  const pid_t pid = spawn(args, dir / "log.txt");
  ASSERT_TRUE(wait_for([&] { return lines_of(dir / "out" / c.growing) > 500; }, 60)) << read_text(dir / "log.txt");
  kill(pid, c.sig);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string log = read_text(dir / "log.txt");
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping: " << log;
  EXPECT_EQ(WEXITSTATUS(status), 0) << log;
  EXPECT_THAT(log, HasSubstr("stopped early by a signal"));
  EXPECT_THAT(log, HasSubstr("device left at zero force"));
  for (const char* csv : c.csvs) expect_whole_lines(dir / "out" / csv);
  if (std::find(c.args.begin(), c.args.end(), "--session-csv") == c.args.end()) {
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "session.csv")) << "only its own files, however it ended";
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    EveryCommand, Signals,
    ::testing::Values(
        SignalCase{"run_int", {"run", "--device", "emulated", "--duration", "60"}, "falcon_run.csv", {"falcon_run.csv"}, SIGINT},
        SignalCase{"run_term", {"run", "--device", "emulated", "--duration", "60"}, "falcon_run.csv", {"falcon_run.csv"}, SIGTERM},
        SignalCase{"run_hup", {"run", "--device", "emulated", "--duration", "60"}, "falcon_run.csv", {"falcon_run.csv"}, SIGHUP},
        SignalCase{"headless_term", {"--headless", "--clock", "real", "--frames", "3000", "--no-panel"}, "wall_run.csv",
                   {"wall_run.csv"}, SIGTERM},
        SignalCase{"experiment_hup", {"experiment", "ball-beam", "--session-csv", "--duration", "60"}, "session.csv",
                   {"session.csv"}, SIGHUP}),
    [](const ::testing::TestParamInfo<SignalCase>& i) { return std::string(i.param.name); });

// Ctrl-C while the Falcon homes: homing stops, the device is at zero force,
// and the run says it never began (exit 130, as a shell's Ctrl-C)
TEST_F(Cli, ASignalDuringHomingEndsItCleanly) {
  const auto log = dir / "log.txt";
  const pid_t pid = spawn({"run", "--device", "emulated", "--duration", "60", "--out", (dir / "out").string()}, log);
  ASSERT_TRUE(wait_for([&] { return read_text(log).find("homing:") != std::string::npos; }, 30)) << read_text(log);
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string text = read_text(log);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 130) << text;
  EXPECT_THAT(text, HasSubstr("homing stopped before it finished"));
  EXPECT_THAT(text, HasSubstr("stopped by a signal before the run began"));
  EXPECT_THAT(text, HasSubstr("device left at zero force"));
  EXPECT_EQ(text.find("running:"), std::string::npos) << "it never ran";
}

// an output folder that takes no files is refused, with the reason, before
// the device does anything
TEST_F(Cli, AnUnwritableOutputFolderIsRefusedBeforeTheDeviceMoves) {
  for (const char* command : {"run --device emulated", "--headless --frames 3", "experiment ball-beam --duration 1"}) {
    const Result r = run(std::string(command) + " --out /proc/self/fd");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("cannot write in output folder '/proc/self/fd': ")) << command;
    EXPECT_THAT(r.output, HasSubstr("choose another with --out")) << command;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("homing"))) << command;
  }
  // and a path that cannot be a folder (under a device, under a file) says what to do too
  for (const char* out : {"/dev/full", "/dev/null/sub"}) {
    const Result r = run(std::string("run --device emulated --out ") + out);
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(std::string("cannot create output folder '") + out + "'")) << r.output;
    EXPECT_THAT(r.output, HasSubstr("choose another with --out")) << r.output;
  }
}

TEST_F(Cli, AnEmptyOutOrConfigIsRefused) {
  for (const char* args : {"run --device emulated --out ''", "--headless --out ' '", "--config ''"}) {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("needs a value")) << args;
  }
}

// a reader that goes away (`| head -1`) fails the output, not the process:
// the run ends at zero force with its rows on disk, and exits 2 for the lost output
TEST_F(Cli, AClosedStdoutDoesNotKillARun) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  close(fds[0]);  // nobody reads
  const std::string out = (dir / "out").string();
  char* argv[] = {const_cast<char*>(FALCONRY_BINARY), const_cast<char*>("run"), const_cast<char*>("--device"),
                  const_cast<char*>("emulated"), const_cast<char*>("--clock"), const_cast<char*>("simulated"),
                  const_cast<char*>("--duration"), const_cast<char*>("2"), const_cast<char*>("--out"),
                  const_cast<char*>(out.c_str()), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_addopen(&actions, 2, (dir / "err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, FALCONRY_BINARY, &actions, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_THAT(read_text(dir / "err.txt"), HasSubstr("cannot write the output"));
  EXPECT_EQ(lines_of(dir / "out" / "falcon_run.csv"), 2001) << "the header and every tick";
}

// A disk slower than the real-time loop, made of a pipe that nobody reads for
// the first 11 s: the ring's 2^15 rows fill in 8.2 s of a 4 kHz run, the rows
// after that are lost, and the run says how many and exits 2; what reached
// the pipe is whole lines, every one of them counted.
TEST_F(Cli, ARealClockRunFasterThanItsDiskReportsTheRowsItLost) {
  const auto out = dir / "out";
  std::filesystem::create_directories(out);
  const auto csv = out / "falcon_run.csv";
  ASSERT_EQ(mkfifo(csv.c_str(), 0600), 0);
  std::size_t lines = 0;
  bool whole = true;
  std::thread reader([&] {
    std::ifstream in(csv);  // opens when the recorder does, before homing
    std::this_thread::sleep_for(std::chrono::seconds(11));
    std::string line;
    while (std::getline(in, line)) {
      ++lines;
      whole = whole && !in.eof();  // a last line without its newline is a cut row
    }
  });
  const Result r = run("run --device emulated --clock real --rate 4000 --duration 12 --out " + out.string());
  reader.join();
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(whole);
  // "N of M rows could not be recorded": M - N rows and the header reached the pipe
  const auto at = r.output.find(" rows could not be recorded to '" + csv.string());
  ASSERT_NE(at, std::string::npos) << r.output;
  const auto line_start = r.output.rfind('\n', at) + 1;
  std::istringstream words(r.output.substr(line_start, at - line_start));
  std::vector<std::string> w{std::istream_iterator<std::string>(words), {}};
  ASSERT_GE(w.size(), 3u) << r.output;
  ASSERT_EQ(w[w.size() - 2], "of") << r.output;
  const std::uint64_t lost = std::stoull(w[w.size() - 3]), total = std::stoull(w.back());
  EXPECT_GT(lost, 0u);
  EXPECT_NEAR(double(total), 48000.0, 2400.0) << "12 s at 4 kHz, less the periods a late loop skips\n" << r.output;
  EXPECT_EQ(lines, total - lost + 1) << "the header and every row not counted lost";
}

// An experiment's own CSV on a disk that fills (a file size limit of 50 kB,
// SIGXFSZ ignored so the write fails as on a full disk): whole lines only,
// the count of rows kept, exit 2 (it said "wrote 600 rows" and exited 0 with
// a cut last line)
TEST_F(Cli, AnExperimentWhoseDiskFillsKeepsWholeLinesAndSaysHowMany) {
  FALCONRY_SKIP_UNDER_A_FILE_SIZE_LIMIT();
  for (const auto& [args, csv] : {std::pair<std::string, std::string>{"experiment ball-beam --duration 0.6", "ball_beam.csv"},
                                  {"experiment needle --penetrations 1", "needle.csv"}}) {
    const auto out = dir / csv;
    const Result r = run_limited("ulimit -f 100; trap '' XFSZ;", args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    const std::string text = read_text(out / csv);
    ASSERT_FALSE(text.empty()) << args;
    EXPECT_EQ(text.back(), '\n') << args << ": the last line is whole";
    const auto rows = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
    EXPECT_GT(rows, 0u) << args;
    EXPECT_THAT(r.output, HasSubstr("failed (File too large): it holds the first " + std::to_string(rows) + " of ")) << args;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("wrote "))) << args;
    // the results, from the rows in memory, are not lost with the CSV: the
    // result line or the insertions' table is printed, and the plot (too big
    // for the limit here) is said to have failed, its cut file removed
    EXPECT_THAT(r.output, HasSubstr(csv == "needle.csv" ? "peak sensor force" : "result: ")) << args;
    EXPECT_THAT(r.output, HasSubstr("the partial file was removed")) << args;
    EXPECT_FALSE(std::filesystem::exists(out / (csv == "needle.csv" ? "needle_force_depth.png" : "ball_beam_torques.png")))
        << args;
  }
}

// an experiment's session.csv (opt-in) that fills the disk is reported, and
// the results, from the rows kept in memory, are written all the same (they
// were skipped)
TEST_F(Cli, AnExperimentsSessionCsvThatFillsTheDiskDoesNotCostTheResults) {
  FALCONRY_SKIP_UNDER_A_FILE_SIZE_LIMIT();
  // 200 kB: the session's 290 kB does not fit, the results' 115 kB and 125 kB do
  const Result r = run_limited("ulimit -f 400; trap '' XFSZ;",
                               "experiment ball-beam --duration 0.6 --session-csv --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("session.csv' failed (File too large): it holds the first "));
  EXPECT_EQ(lines_of(dir / "ball_beam.csv"), 601) << "the header and every tick";
  EXPECT_TRUE(std::filesystem::exists(dir / "ball_beam_torques.png"));
}

// a headless run's and run's CSV that fill the disk are named as they are
// (headless blamed a session.csv it then renamed), and the frames and the plot,
// drawn from the rows kept in memory, are written all the same (they were skipped)
TEST_F(Cli, ARunsCsvThatFillsTheDiskIsNamedAndDoesNotCostItsPictures) {
  FALCONRY_SKIP_UNDER_A_FILE_SIZE_LIMIT();
  struct Case {
    std::string args, csv, picture, blocks;  // a file size limit the CSV overruns and the picture fits
  };
  // (the CSVs 92 kB and 360 kB, the pictures 20 kB and 120 kB; a cut picture is removed)
  for (const Case& c : {Case{"--headless --frames 10", "wall_run.csv", "frame_0009.png", "100"},
                        Case{"run --device emulated --clock simulated --duration 2", "falcon_run.csv", "falcon_run.png",
                             "400"}}) {
    const auto out = dir / c.csv;
    const Result r = run_limited("ulimit -f " + c.blocks + "; trap '' XFSZ;", c.args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr((out / c.csv).string() + "' failed (File too large): it holds the first ")) << c.args;
    // what it kept, not that it wrote
    EXPECT_THAT(r.output, HasSubstr(" rows in " + (out / c.csv).string())) << c.args;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr(" rows to "))) << c.args;
    const std::string text = read_text(out / c.csv);
    ASSERT_FALSE(text.empty()) << c.args;
    EXPECT_EQ(text.back(), '\n') << c.args;
    EXPECT_TRUE(std::filesystem::exists(out / c.picture)) << c.args << ": " << r.output;
  }
}

// a control character on the command line is quoted escaped, in Falconry's
// own messages and in the option parser's; a path with one is refused
TEST_F(Cli, AControlCharacterOnTheCommandLineIsQuotedEscaped) {
  const Result path = run("--headless --frames 1 --out \"$(printf 'a\\033b')\"");
  EXPECT_EQ(path.exit_code, 2) << path.output;
  EXPECT_THAT(path.output, HasSubstr("--out 'a\\u001Bb' holds a control character"));
  const Result option = run("--device \"$(printf 'x\\033[31m')\"");
  EXPECT_EQ(option.exit_code, 2) << option.output;
  EXPECT_THAT(option.output, HasSubstr("x\\u001B[31m"));
  // U+009B, C1's CSI: a terminal obeys it as it obeys ESC [
  const Result c1 = run("run --serial \"$(printf 'F\302\2332J')\"");
  EXPECT_EQ(c1.exit_code, 2) << c1.output;
  EXPECT_THAT(c1.output, HasSubstr("--serial 'F\\u009B2J' holds a control character"));
  EXPECT_EQ(c1.output.find("\302\233"), std::string::npos) << c1.output;
  for (const Result& r : {path, option}) EXPECT_EQ(r.output.find('\033'), std::string::npos) << r.output;
}

// an experiment's output name taken by a folder is refused before the run
// (it ran the whole experiment, then said "disk full?")
TEST_F(Cli, AnExperimentsOutputTakenByAFolderIsRefusedBeforeTheRun) {
  for (const auto& [args, name] : {std::pair<std::string, std::string>{"experiment ball-beam --duration 1", "ball_beam.csv"},
                                   {"experiment needle --penetrations 1", "needle_force_depth.png"}}) {
    std::filesystem::create_directories(dir / name / "inside");
    const Result r = run(args + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    const std::string taken = (dir / name).string() + "' is there and is not a file";
    EXPECT_THAT(r.output, HasSubstr(taken)) << args;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("loop: "))) << args << ": before the run";
    std::filesystem::remove_all(dir / name);
  }
}

TEST_F(Cli, HelpThatCannotBeWrittenIsAnError) {
  const Result full = run_shell(std::string("'") + FALCONRY_BINARY + "' --help 2>&1 >/dev/full");
  EXPECT_EQ(full.exit_code, 2);
  EXPECT_THAT(full.output, HasSubstr("cannot write the help"));
  EXPECT_EQ(run("--help").exit_code, 0);
}

// This machine (and CI) has no Falcon: the listing says so and how to check.
TEST_F(Cli, DevicesWithoutAFalconSaysWhatToCheck) {
  const Result r = run("devices");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no Falcon connected (looked for USB 0403:cb48)"));
}

TEST_F(Cli, KinAnswersLineByLine) {
  const Result r = run("kin", "{\"device\":\"falcon\",\"encoders\":[0,0,0]}\nbad\n");
  EXPECT_EQ(r.exit_code, 2) << "a line was bad input";
  EXPECT_THAT(r.output, HasSubstr("1 line got an error answer"));
  EXPECT_THAT(r.output, HasSubstr("\"converged\":true"));
  EXPECT_THAT(r.output, HasSubstr("{\"error\":"));
}

// kin under a stream of requests that never ends: a signal stops it (it
// ignored SIGINT, SIGTERM and SIGHUP and ran until killed), and so does a
// reader that goes away (`| head -1` spun forever at full CPU)
TEST_F(Cli, KinUnderAnEndlessStreamStopsForASignalAndForAClosedReader) {
  const std::string request = "'{\"device\":\"falcon\",\"encoders\":[0,0,0]}'";
  const std::string bin = std::string("timeout -s KILL 30 '") + FALCONRY_BINARY + "'";
  for (const char* sig : {"INT", "TERM", "HUP"}) {
    const Result r = run_shell("yes " + request + " | timeout --preserve-status -s " + sig + " 1 " + bin +
                               " kin 2>&1 >/dev/null");
    EXPECT_EQ(r.exit_code, 0) << sig << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("kin stopped by a signal")) << sig;
  }
  const Result head = run_shell("yes " + request + " | { " + bin + " kin 2>'" + (dir / "err").string() +
                                "'; echo $? > '" + (dir / "rc").string() + "'; } | head -1");
  EXPECT_THAT(head.output, HasSubstr("\"converged\":true"));
  EXPECT_EQ(read_text(dir / "rc"), "2\n") << "the output was lost: " << read_text(dir / "err");
  EXPECT_THAT(read_text(dir / "err"), HasSubstr("cannot write the output"));
}

}  // namespace
