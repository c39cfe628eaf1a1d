// Two real processes, a teleoperation link's two ends, over Cyclone DDS on
// the loopback interface only (multicast off), each test in a DDS domain and
// a topic namespace of its own, every run bounded by its --duration:
// discovery, 1 kHz with no sample lost, the slave killed (the master's force
// is zero from the first tick past the deadline) and back, and an impaired link.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/spawn.hpp"
#include "tests/support/temp_path.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  return falconry::testing::spawn_falconry(args, log);
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

// the columns of a CSV by name, every row
std::map<std::string, std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::size_t i = 0;
    for (std::string cell; std::getline(ss, cell, ',') && i < names.size(); ++i)
      cols[names[i]].push_back(std::strtod(cell.c_str(), nullptr));
  }
  return cols;
}

class TeleopProcesses : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = falconry::testing::temp("teleop_processes");
    fs::create_directories(dir);
    // a domain and a namespace of this process' own: tests side by side do not meet
    domain = std::to_string(1 + getpid() % 200);
    ns = "t";
    ns.append(std::to_string(getpid()));
  }
  void TearDown() override { fs::remove_all(dir); }
  std::vector<std::string> common(const std::string& role) {
    return {"teleop", role, "--loopback", "--domain", domain, "--namespace", ns};
  }
  std::vector<std::string> slave(double seconds, std::vector<std::string> more = {}, const char* out = "slave") {
    std::vector<std::string> a = common("slave");
    a.insert(a.end(), {"--duration", std::to_string(seconds), "--out", (dir / out).string()});
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
  std::vector<std::string> master(double seconds, std::vector<std::string> more = {}) {
    std::vector<std::string> a = common("master");
    a.insert(a.end(), {"--headless", "--device", "emulated-dual-falcon", "--duration", std::to_string(seconds),
                       "--record", "--out", (dir / "master").string()});
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
  fs::path dir;
  std::string domain, ns;
};

TEST_F(TeleopProcesses, TheyFindEachOtherAndLoseNoSampleAt1kHzFor5s) {
  const pid_t s = spawn(slave(60), dir / "slave.log");
  const pid_t m = spawn(master(5), dir / "master.log");
  const int master_code = wait_exit(m);
  kill(s, SIGTERM);  // as Ctrl-C: the slave ends at its next tick, and says what it saw
  const int slave_code = wait_exit(s);
  const std::string ml = read_text(dir / "master.log"), sl = read_text(dir / "slave.log");
  EXPECT_EQ(master_code, 0) << ml;
  EXPECT_EQ(slave_code, 0) << sl;
  EXPECT_THAT(ml, HasSubstr("teleop: the slave is there (tdpa channel, 1000 Hz, scene needle)"));
  EXPECT_THAT(sl, HasSubstr("teleop: the master is there (tdpa channel, 1000 Hz"));
  // every sample of the master's 5 s came, and every one of the slave's answers
  EXPECT_THAT(ml, HasSubstr(" 0 lost, 0 reordered")) << ml;
  EXPECT_THAT(sl, HasSubstr(" 0 lost, 0 reordered")) << sl;
  EXPECT_THAT(sl, HasSubstr("1 parameter set from the master applied"));
  // why it ended is its last line, after the summaries
  const std::string last = "teleop slave: stopped by SIGTERM\n";
  EXPECT_TRUE(sl.size() >= last.size() && sl.compare(sl.size() - last.size(), last.size(), last) == 0) << sl;
  const auto rows = read_csv(dir / "master" / "teleop_master.csv");
  ASSERT_GT(rows.at("t_s").size(), 4500u);
  double up = 0.0;
  for (double v : rows.at("link_up")) up += v;
  EXPECT_GT(up, 4000.0);
  EXPECT_THAT(ml, HasSubstr("device left at zero force"));
}

TEST_F(TeleopProcesses, ASignalDuringTheMastersHomingIsAnInterruptedRun) {
  // the emulated stylus homes for seconds: SIGTERM comes in the middle
  const pid_t m = spawn(master(10), dir / "master.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  kill(m, SIGTERM);
  const int code = wait_exit(m);
  const std::string ml = read_text(dir / "master.log");
  EXPECT_EQ(code, 130) << "as every other command stopped by a signal, not 2 (bad input)\n" << ml;
  EXPECT_THAT(ml, HasSubstr("zero force")) << ml;
}

TEST_F(TeleopProcesses, TheMastersForceIsZeroPastTheDeadlineWhenTheSlaveIsKilledAndComesBack) {
  pid_t s = spawn(slave(30), dir / "slave.log");
  const pid_t m = spawn(master(10, {"--deadline-ms", "20"}), dir / "master.log");
  std::this_thread::sleep_for(std::chrono::seconds(5));
  kill(s, SIGKILL);
  wait_exit(s);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  s = spawn(slave(30), dir / "slave2.log");
  const int master_code = wait_exit(m);
  kill(s, SIGTERM);
  wait_exit(s);
  const std::string ml = read_text(dir / "master.log");
  EXPECT_EQ(master_code, 0) << ml;
  const auto rows = read_csv(dir / "master" / "teleop_master.csv");
  const auto& age = rows.at("link_age_s");
  const auto &fx = rows.at("fx_N"), &fy = rows.at("fy_N"), &fz = rows.at("fz_N");
  const auto& up = rows.at("link_up");
  std::size_t past = 0, forced = 0, back = 0;
  bool was_down = false;
  for (std::size_t i = 0; i < age.size(); ++i) {
    const double f = std::hypot(fx[i], fy[i], fz[i]);
    if (up[i] > 0.5 && f > 0.0) ++forced;
    // 5 ms past the 20 ms deadline and later: nothing in the hand
    if (age[i] > 0.020 + 0.005) {
      ++past;
      EXPECT_EQ(f, 0.0) << "row " << i << " age " << age[i];
    }
    if (up[i] < 0.5 && age[i] > 0.0) was_down = true;
    if (was_down && up[i] > 0.5) ++back;
  }
  EXPECT_GT(past, 500u) << "the slave was gone for two seconds";
  EXPECT_GT(forced, 1000u) << "the slave's force reached the hand before and after";
  EXPECT_GT(back, 1000u) << "the link came back with the new slave";
  // the new slave is a new session, followed at once (not dropped as older than the old one's packets)
  EXPECT_THAT(ml, HasSubstr("teleop master: the link is down: nothing from the slave for 20 ms (no force)"));
  EXPECT_THAT(ml, HasSubstr("teleop master: the link is up again, a new slave"));
  // (taken as late, its every packet would count as reordered: thousands; a
  // loaded machine's few held past the deadline on their way count there too)
  const std::size_t summary = ml.find("teleop master: link: ");
  ASSERT_NE(summary, std::string::npos) << ml;
  const std::size_t at = ml.find(" reordered", summary);
  ASSERT_NE(at, std::string::npos) << ml;
  const std::size_t from = ml.rfind(' ', at - 1) + 1;
  EXPECT_LT(std::stoul(ml.substr(from, at - from)), 100u) << ml.substr(summary);
  EXPECT_THAT(ml, HasSubstr("device left at zero force"));
}

TEST_F(TeleopProcesses, AnImpairedLinkDelaysAndLosesWhatItIsToldAndTheMasterStaysWithinItsLimits) {
  const std::vector<std::string> impair{"--delay-ms", "20", "--loss", "0.05", "--jitter-ms", "1"};
  const pid_t s = spawn(slave(60, impair), dir / "slave.log");
  const pid_t m = spawn(master(6, impair), dir / "master.log");
  const int master_code = wait_exit(m);
  kill(s, SIGTERM);
  EXPECT_EQ(wait_exit(s), 0) << read_text(dir / "slave.log");
  const std::string ml = read_text(dir / "master.log");
  EXPECT_EQ(master_code, 0) << ml;
  EXPECT_THAT(ml, HasSubstr("link impairment delay 20 ms, jitter 1 ms (exponential), loss 5 %"));
  const auto rows = read_csv(dir / "master" / "teleop_master.csv");
  const auto& delay = rows.at("link_delay_s");
  const auto& lost = rows.at("link_lost");
  const auto& received = rows.at("link_up");
  ASSERT_FALSE(delay.empty());
  // 20 ms each way, a millisecond's jitter and each end's wait for its next
  // tick: a round trip of some 43 ms, half of it shown
  EXPECT_GT(delay.back(), 0.020);
  EXPECT_LT(delay.back(), 0.026);
  // about 5 % of some 5000 samples (the master sees what the slave sent through the loss)
  EXPECT_GT(lost.back(), 100.0);
  EXPECT_LT(lost.back(), 600.0);
  (void)received;
  EXPECT_THAT(ml, HasSubstr("0 ticks at a force or torque limit"));
}

TEST_F(TeleopProcesses, ASecondSlaveOnTheSameTopicsIsIgnoredAndSaid) {
  const pid_t s1 = spawn(slave(60), dir / "slave.log");
  const pid_t m = spawn(master(10), dir / "master.log");
  std::this_thread::sleep_for(std::chrono::seconds(5));
  const pid_t s2 = spawn(slave(60, {}, "slave2"), dir / "slave2.log");
  const int master_code = wait_exit(m);
  kill(s1, SIGTERM);
  kill(s2, SIGTERM);
  wait_exit(s1);
  wait_exit(s2);
  const std::string ml = read_text(dir / "master.log");
  EXPECT_EQ(master_code, 2) << ml;
  EXPECT_THAT(ml, HasSubstr("falconry: a second slave answered on domain"));
  EXPECT_THAT(ml, HasSubstr("stop it, or give each pair its own --namespace"));
  EXPECT_THAT(ml, HasSubstr("device left at zero force"));
}

// A second master on a pair's topics: the slave follows the first, so the
// second feels nothing of its packets, says so and exits 2; the slave
// applies only the first master's gains and refuses the second's.
TEST_F(TeleopProcesses, ASecondMasterIsNotFollowedFeelsNothingAndItsGainsAreRefused) {
  const pid_t s = spawn(slave(60), dir / "slave.log");
  const pid_t first = spawn(master(12), dir / "master.log");
  std::this_thread::sleep_for(std::chrono::seconds(5));
  std::vector<std::string> b = common("master");
  b.insert(b.end(), {"--headless", "--device", "emulated-dual-falcon", "--duration", "4", "--record", "--out",
                     (dir / "master2").string()});
  const pid_t second = spawn(b, dir / "master2.log");
  const int second_code = wait_exit(second);
  const int first_code = wait_exit(first);
  kill(s, SIGTERM);
  const int slave_code = wait_exit(s);
  const std::string m1 = read_text(dir / "master.log"), m2 = read_text(dir / "master2.log"),
                    sl = read_text(dir / "slave.log");
  EXPECT_EQ(second_code, 2) << m2;
  EXPECT_THAT(m2, HasSubstr("follows another master ("));
  EXPECT_THAT(m2, HasSubstr("nothing of them felt): stop the other master, or give each pair its own --namespace"));
  EXPECT_THAT(m2, HasSubstr("device left at zero force"));
  EXPECT_EQ(first_code, 0) << m1;
  EXPECT_EQ(slave_code, 2) << sl;
  EXPECT_THAT(sl, HasSubstr("1 parameter set from the master applied"));
  EXPECT_THAT(sl, HasSubstr("parameter set from another master refused"));
  // nothing of the slave reached the second master's hand: the link never up, every packet counted, and
  // no force beyond the dual-Falcon rig's own (its stylus' constraint, under 0.1 N; the skin pushes 1.3 N)
  const auto rows = read_csv(dir / "master2" / "teleop_master.csv");
  ASSERT_GT(rows.at("t_s").size(), 1000u) << m2;
  for (double v : rows.at("link_up")) ASSERT_EQ(v, 0.0);
  for (const char* c : {"fx_N", "fy_N", "fz_N"})
    for (double v : rows.at(c)) ASSERT_LT(std::abs(v), 0.1) << c;
  EXPECT_GT(rows.at("link_not_followed").back(), 1000.0);
}

TEST_F(TeleopProcesses, EndsThatDisagreeOnTheChannelRefuseEachOther) {
  const pid_t s = spawn(slave(20, {"--channel", "wave"}), dir / "slave.log");
  const pid_t m = spawn(master(20), dir / "master.log");
  const int master_code = wait_exit(m);
  const int slave_code = wait_exit(s);
  const std::string ml = read_text(dir / "master.log");
  EXPECT_EQ(master_code, 2) << ml;
  EXPECT_EQ(slave_code, 2) << read_text(dir / "slave.log");
  EXPECT_THAT(ml, HasSubstr("the other end runs the wave channel, this one tdpa: give both the same --channel"));
  EXPECT_THAT(ml, HasSubstr("at zero force"));
}

// seed 000's insertions across a link whose slave is a process of its own
// (`experiment teleop-delay --remote`): at 50 ms each way the direct
// coupling hands the hand joules and the TDPA does not, as in one process
TEST_F(TeleopProcesses, TheDelayExperimentRunsItsSlavesInProcessesOfTheirOwn) {
  const fs::path out = dir / "experiment";
  const pid_t e = spawn({"experiment", "teleop-delay", "--remote", "--domain", domain, "--delays", "50", "--channel",
                         "direct,tdpa", "--out", out.string()},
                        dir / "experiment.log");
  const int code = wait_exit(e);
  const std::string log = read_text(dir / "experiment.log");
  ASSERT_EQ(code, 0) << log;
  EXPECT_THAT(log, HasSubstr("each slave a process of its own over DDS (loopback, domain " + domain + ")"));
  const std::string csv = read_text(out / "teleop_delay.csv");
  EXPECT_THAT(csv, HasSubstr("50,direct,coupled,"));
  EXPECT_THAT(csv, HasSubstr("50,tdpa,coupled,"));
  const auto rows = read_csv(out / "teleop_delay.csv");
  ASSERT_EQ(rows.at("stable").size(), 2u) << csv;
  // direct: unstable, and by far (in one process: 6.6 J)
  EXPECT_EQ(rows.at("stable")[0], 0.0) << csv;
  EXPECT_GT(rows.at("max_energy_generated_J")[0], 0.1) << csv;
  // the TDPA: stable, and the needle still goes in
  EXPECT_EQ(rows.at("stable")[1], 1.0) << csv;
  EXPECT_LT(rows.at("max_energy_generated_J")[1], 0.005) << csv;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(rows.at("deepest_m")[i], 0.015) << csv;
    EXPECT_EQ(rows.at("lost")[i], 0.0) << csv;
    EXPECT_EQ(rows.at("link_as_asked")[i], 1.0) << csv;
  }
  // each slave was a process, took the master's gains (the coupled scheme) and said what it saw
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_NE(csv.find(",process\n"), std::string::npos) << csv;
  for (const char* name : {"teleop_slave_direct_50ms.log", "teleop_slave_tdpa_50ms.log"}) {
    const std::string sl = read_text(out / name);
    EXPECT_THAT(sl, HasSubstr("1 parameter set from the master applied")) << name << ": " << sl;
    EXPECT_THAT(sl, HasSubstr("delay 5")) << name << ": " << sl;  // half the round trip: 50 ms and a little
  }
}

// the pid of the slave an experiment started (its namespace names the experiment's pid), or 0
pid_t experiments_slave(pid_t experiment) {
  // ([f]: the pattern does not match the shell that runs pgrep)
  const std::string command = "pgrep -f 'namespace [f]alconry_teleop_delay_" + std::to_string(experiment) + "_'";
  FILE* p = popen(command.c_str(), "r");
  if (!p) return 0;
  long pid = 0;
  if (std::fscanf(p, "%ld", &pid) != 1) pid = 0;
  pclose(p);
  return static_cast<pid_t>(pid);
}

bool alive(pid_t pid) { return kill(pid, 0) == 0; }

// an experiment in the background, writing to `out`, once its slave is there (`slave`: 0 if it never came)
pid_t experiment_with_slave(std::vector<std::string> args, const fs::path& out, const fs::path& log, pid_t& slave) {
  args.insert(args.end(), {"--out", out.string()});
  const pid_t e = spawn(args, log);
  slave = 0;
  for (int i = 0; i < 200 && !slave; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    slave = experiments_slave(e);
  }
  return e;
}

// A slave whose experiment is killed outright goes with it; one killed
// under a running experiment ends that run at once, named, with nothing
// half-measured written.
TEST_F(TeleopProcesses, TheDelayExperimentsSlaveGoesWithItAndItsDeathIsSaid) {
  const std::vector<std::string> args{"experiment", "teleop-delay", "--remote", "--domain", domain, "--delays", "0",
                                      "--channel", "tdpa", "--penetrations", "1"};
  {
    pid_t slave = 0;
    const pid_t e = experiment_with_slave(args, dir / "killed", dir / "killed.log", slave);
    ASSERT_GT(slave, 0) << read_text(dir / "killed.log");
    std::this_thread::sleep_for(std::chrono::seconds(2));
    kill(e, SIGKILL);
    EXPECT_EQ(wait_exit(e), 128 + SIGKILL);
    bool gone = false;
    for (int i = 0; i < 100 && !gone; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      gone = !alive(slave) || experiments_slave(e) == 0;
    }
    EXPECT_TRUE(gone) << "the slave outlived its experiment";
    if (!gone) kill(slave, SIGKILL);
  }
  {
    pid_t slave = 0;
    const pid_t e = experiment_with_slave(args, dir / "slave_killed", dir / "slave_killed.log", slave);
    ASSERT_GT(slave, 0) << read_text(dir / "slave_killed.log");
    std::this_thread::sleep_for(std::chrono::seconds(4));  // under way: the device homed, the link up
    kill(slave, SIGKILL);
    const auto killed = std::chrono::steady_clock::now();
    const int code = wait_exit(e);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
    const std::string log = read_text(dir / "slave_killed.log");
    EXPECT_EQ(code, 2) << log;
    EXPECT_THAT(log, HasSubstr("tdpa at 0 ms: the slave was killed by signal 9 during the run; its output is in"));
    EXPECT_THAT(log, HasSubstr("no run ended: nothing written"));
    EXPECT_THAT(log, HasSubstr("device left at zero force"));
    EXPECT_LT(took, 3.0) << "the run went on without its slave";
    EXPECT_FALSE(fs::exists(dir / "slave_killed" / "teleop_delay.csv"));
  }
  {
    // a second slave on a run's topics: the run is not trusted, and said so
    pid_t slave = 0;
    const pid_t e = experiment_with_slave(args, dir / "second", dir / "second.log", slave);
    ASSERT_GT(slave, 0) << read_text(dir / "second.log");
    std::string ns_of_run = "falconry_teleop_delay_";
    ns_of_run.append(std::to_string(e)).append("_1");
    const pid_t second = spawn({"teleop", "slave", "--loopback", "--domain", domain, "--namespace", ns_of_run,
                                "--duration", "20", "--out", (dir / "second_slave").string()},
                               dir / "second_slave.log");
    const int code = wait_exit(e);
    kill(second, SIGTERM);
    wait_exit(second);
    const std::string log = read_text(dir / "second.log");
    EXPECT_EQ(code, 2) << log;
    EXPECT_THAT(log, HasSubstr("tdpa at 0 ms: a second slave answered on domain " + domain + " under rt/" + ns_of_run));
    EXPECT_FALSE(fs::exists(dir / "second" / "teleop_delay.csv"));
  }
  {
    // Ctrl-C mid-run: exit 130, the run cut short left out, its slave gone
    pid_t slave = 0;
    const pid_t e = experiment_with_slave(args, dir / "interrupted", dir / "interrupted.log", slave);
    ASSERT_GT(slave, 0) << read_text(dir / "interrupted.log");
    std::this_thread::sleep_for(std::chrono::seconds(4));
    kill(e, SIGINT);
    const int code = wait_exit(e);
    const std::string log = read_text(dir / "interrupted.log");
    EXPECT_EQ(code, 130) << log;
    EXPECT_THAT(log, HasSubstr("stopped by a signal during tdpa at 0 ms: that run is left out\ndevice left at zero force"));
    EXPECT_THAT(log, HasSubstr("no run ended: nothing written"));
    EXPECT_FALSE(fs::exists(dir / "interrupted" / "teleop_delay.csv"));
    EXPECT_FALSE(alive(slave) && experiments_slave(e) == slave) << "the slave outlived its experiment";
  }
}

}  // namespace
