// The DDS link's figures on this machine (docs/network.md):
//   net_bench tick        what a tick's send and take cost the haptic thread (Google Benchmark)
//   --fifo                the measuring threads at SCHED_FIFO 80, as a haptic thread is
//   --woken               each end's writer thread woken by every packet, as when
//                         DdsOptions::tick_period is 0 (the default: it keeps the beat)
//   net_bench rtt [S]     the round trip of a 1 kHz state exchange between two processes, and each way
//                         (one send() to the other end's take(), on the steady clock both share)
//                         (this one and a `net_bench pong` it starts), over S seconds
//                         (default 60), its p50 and p99 beside ddsperf's own ping-pong at
//                         1 kHz in the same run, and the samples lost
// Both ends on the loopback interface, multicast off, in a domain of their own.
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "engine/net/dds_link.hpp"

extern char** environ;

namespace {

using falconry::Nanos;
using falconry::engine::MasterPacket;
using falconry::engine::SlavePacket;
using falconry::engine::net::DdsEndpoint;
using falconry::engine::net::DdsOptions;
using Clock = std::chrono::steady_clock;

constexpr const char* kLoopbackXml =
    "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General><Interfaces>"
    "<NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers>"
    "<Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

// with --fifo: the calling thread as a haptic thread is, SCHED_FIFO 80, where the system grants it
bool g_fifo = false;
bool g_woken = false;  // --woken
void as_haptic_thread() {
  if (!g_fifo) return;
  sched_param sp{};
  sp.sched_priority = 80;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
    std::fprintf(stderr, "net_bench: SCHED_FIFO refused; the figures are of a normal thread\n");
}

// the exchange's pace: a 1 kHz haptic loop's
constexpr Nanos kPeriod{std::chrono::milliseconds(1)};

DdsOptions options(int domain) {
  DdsOptions o;
  o.domain = domain;
  o.loopback = true;
  o.topic_namespace = "net_bench";
  o.tick_period = g_woken ? Nanos{0} : kPeriod;  // both ends send once a period, as a haptic loop's ticks do
  return o;
}

std::unique_ptr<DdsEndpoint> open(DdsEndpoint::Role role, int domain) {
  std::string error;
  auto e = DdsEndpoint::open(role, options(domain), error);
  if (!e) {
    std::fprintf(stderr, "net_bench: %s\n", error.c_str());
    std::exit(2);
  }
  return e;
}


// --- the tick's cost ---

void BM_SendAndTake(benchmark::State& state) {
  const int domain = 200 + getpid() % 30;
  auto master = open(DdsEndpoint::Role::kMaster, domain);
  auto slave = open(DdsEndpoint::Role::kSlave, domain);
  // the slave answers every packet, from its own thread, as the other end would
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    MasterPacket in;
    SlavePacket out;
    while (!stop) {
      if (!slave->wait(std::chrono::milliseconds(10))) continue;
      while (slave->take(in)) {
        out.stamp.seq = in.stamp.seq;
        slave->send(out, nullptr);
      }
    }
  });
  MasterPacket p;
  SlavePacket back;
  std::uint64_t got = 0;
  as_haptic_thread();
  auto next = Clock::now();
  for (auto _ : state) {
    // a tick's pace, outside the timing: as a haptic loop's, on an absolute schedule
    next += kPeriod;
    std::this_thread::sleep_until(next);
    const auto start = Clock::now();
    p.stamp.seq += 1;
    master->send(p);
    while (master->take(back)) ++got;
    benchmark::DoNotOptimize(back);
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  stop = true;
  echo.join();
  state.counters["answers"] = static_cast<double>(got);
}
BENCHMARK(BM_SendAndTake)->Iterations(10000)->Repetitions(3)->ReportAggregatesOnly(true)->UseManualTime();

// --- the round trip ---

// the machine's steady clock, which both processes share
Nanos since_boot() { return std::chrono::duration_cast<Nanos>(Clock::now().time_since_epoch()); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

int pong(int domain, double seconds) {
  auto slave = open(DdsEndpoint::Role::kSlave, domain);
  as_haptic_thread();
  MasterPacket in;
  SlavePacket out;
  std::uint64_t received = 0, first = 0, last = 0;
  std::vector<double> there_us;  // the ping's send to this end's take (one machine: one steady clock)
  const auto end = Clock::now() + std::chrono::duration<double>(seconds + 10.0);
  while (Clock::now() < end) {
    if (!slave->wait(std::chrono::milliseconds(50))) {
      if (received > 0 && Clock::now() > end - std::chrono::seconds(9)) break;
      continue;
    }
    while (slave->take(in)) {
      if (in.stamp.seq == 0) return 0;  // the ping's end
      if (received == 0) first = in.stamp.seq;
      last = std::max(last, in.stamp.seq);
      ++received;
      there_us.push_back(1e-3 * static_cast<double>((since_boot() - in.stamp.sent).count()));
      out.stamp.seq = in.stamp.seq;
      out.stamp.sent = since_boot();
      out.stamp.echo_seq = in.stamp.seq;
      out.stamp.echo_sent = in.stamp.sent;
      slave->send(out, nullptr);
    }
    if (last > 0 && last >= static_cast<std::uint64_t>(seconds * 1000.0)) {
      std::printf("pong: received %llu of %llu; the ping's send to the pong's take: p50 %.1f us, p99 %.1f us\n",
                  static_cast<unsigned long long>(received), static_cast<unsigned long long>(last - first + 1),
                  percentile(there_us, 0.5), percentile(there_us, 0.99));
      std::fflush(stdout);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      return 0;
    }
  }
  std::printf("pong: received %llu of %llu\n", static_cast<unsigned long long>(received),
              static_cast<unsigned long long>(last >= first && received ? last - first + 1 : 0));
  return 0;
}

// ddsperf's own ping-pong at 1 kHz for `seconds` in this domain: its per-second p50s and p99s
void ddsperf(int domain, double seconds, std::vector<double>& p50, std::vector<double>& p99) {
  setenv("CYCLONEDDS_URI", kLoopbackXml, 1);
  const std::string d = std::to_string(domain), dur = std::to_string(static_cast<int>(seconds));
  const std::string pong_cmd = "ddsperf -i " + d + " -D " + std::to_string(static_cast<int>(seconds) + 5) + " pong >/dev/null 2>&1 &";
  if (std::system(pong_cmd.c_str()) != 0) return;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::string ping_cmd = "ddsperf -i " + d + " -D " + dur + " ping 1000Hz 2>&1";
  FILE* f = popen(ping_cmd.c_str(), "r");
  if (!f) return;
  char line[512];
  while (std::fgets(line, sizeof line, f)) {
    const char* a = std::strstr(line, " 50% ");
    const char* b = std::strstr(line, " 99% ");
    if (!a || !b) continue;
    p50.push_back(std::strtod(a + 5, nullptr));
    p99.push_back(std::strtod(b + 5, nullptr));
  }
  pclose(f);
  unsetenv("CYCLONEDDS_URI");
}

int rtt(const char* self, double seconds) {
  const int domain = 170 + getpid() % 30;
  // ddsperf first, on its own domain's traffic alone
  std::vector<double> perf50, perf99;
  ddsperf(domain, std::min(seconds, 20.0), perf50, perf99);
  // then ours: a pong process, and a ping at 1 kHz from here
  const std::string d = std::to_string(domain), s = std::to_string(seconds);
  std::vector<char*> argv{const_cast<char*>(self), const_cast<char*>("pong"), const_cast<char*>(d.c_str()),
                          const_cast<char*>(s.c_str())};
  if (g_fifo) argv.push_back(const_cast<char*>("--fifo"));
  if (g_woken) argv.push_back(const_cast<char*>("--woken"));
  argv.push_back(nullptr);
  int pipefd[2];
  if (pipe(pipefd) != 0) return 2;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipefd[1], 1);
  pid_t child = 0;
  if (posix_spawn(&child, self, &actions, nullptr, argv.data(), environ) != 0) return 2;
  close(pipefd[1]);
  auto master = open(DdsEndpoint::Role::kMaster, domain);
  as_haptic_thread();
  // until the pong answers
  MasterPacket p;
  SlavePacket back;
  for (int i = 0; i < 500; ++i) {
    p.stamp.seq = 1;
    master->send(p);
    if (master->wait(std::chrono::milliseconds(20)) && master->take(back)) break;
  }
  std::vector<double> rtt_us, back_us;
  std::uint64_t timeouts = 0;
  const int n = static_cast<int>(seconds * 1000.0);
  auto next = Clock::now();
  for (int k = 1; k <= n; ++k) {
    next += kPeriod;
    std::this_thread::sleep_until(next);
    p.stamp.seq = static_cast<std::uint64_t>(k) + 1;
    const auto sent = Clock::now();
    p.stamp.sent = std::chrono::duration_cast<Nanos>(sent.time_since_epoch());
    master->send(p);
    bool answered = false;
    while (!answered && Clock::now() - sent < std::chrono::milliseconds(5)) {
      if (!master->wait(std::chrono::microseconds(500))) continue;
      while (master->take(back))
        if (back.stamp.echo_seq == p.stamp.seq) {
          answered = true;
          back_us.push_back(1e-3 * static_cast<double>((since_boot() - back.stamp.sent).count()));
        }
    }
    if (answered) rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
    else ++timeouts;
  }
  p.stamp.seq = 0;
  master->send(p);
  char line[256] = {};
  FILE* from_pong = fdopen(pipefd[0], "r");
  std::string pong_said;
  while (from_pong && std::fgets(line, sizeof line, from_pong)) pong_said += line;
  int status = 0;
  waitpid(child, &status, 0);
  std::printf("Falconry's 1 kHz state exchange, two processes, %g s: round trip p50 %.1f us, p99 %.1f us, max %.1f us "
              "(%zu answered, %llu not within 5 ms)\n",
              seconds, percentile(rtt_us, 0.5), percentile(rtt_us, 0.99), percentile(rtt_us, 1.0), rtt_us.size(),
              static_cast<unsigned long long>(timeouts));
  std::printf("%s", pong_said.c_str());
  std::printf("the pong's send to the ping's take: p50 %.1f us, p99 %.1f us\n", percentile(back_us, 0.5),
              percentile(back_us, 0.99));
  if (!perf50.empty()) {
    std::printf("ddsperf ping-pong at 1 kHz, %zu s in the same run: p50 %.1f us, p99 %.1f us (medians of its "
                "per-second figures)\n",
                perf50.size(), percentile(perf50, 0.5), percentile(perf99, 0.5));
    std::printf("ratio: p50 %.2f, p99 %.2f (target: within 1.5)\n", percentile(rtt_us, 0.5) / percentile(perf50, 0.5),
                percentile(rtt_us, 0.99) / percentile(perf99, 0.5));
  } else {
    std::printf("ddsperf gave no figures (is cyclonedds-tools installed?)\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc;) {
    bool* flag = std::strcmp(argv[i], "--fifo") == 0 ? &g_fifo : std::strcmp(argv[i], "--woken") == 0 ? &g_woken : nullptr;
    if (!flag) {
      ++i;
      continue;
    }
    *flag = true;
    for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
    --argc;
  }
  if (argc >= 2 && std::strcmp(argv[1], "pong") == 0 && argc >= 4) return pong(std::atoi(argv[2]), std::atof(argv[3]));
  if (argc >= 2 && std::strcmp(argv[1], "rtt") == 0) return rtt(argv[0], argc >= 3 ? std::atof(argv[2]) : 60.0);
  if (argc >= 2 && std::strcmp(argv[1], "tick") == 0) {
    int bargc = 1;
    benchmark::Initialize(&bargc, argv);
    benchmark::RunSpecifiedBenchmarks();
    return 0;
  }
  std::fprintf(stderr, "usage: net_bench [--fifo] [--woken] tick | rtt [seconds]\n");
  return 2;
}
