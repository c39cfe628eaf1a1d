// The real-time path allocates nothing: every scene on every emulated device,
// run by the product's own session (rig, emulators and their hands, the
// scene's scripted player, the haptic runtime, the recorder), with every heap
// allocation made inside a tick on the haptic thread counted. This program
// replaces malloc and its relatives (glibc calls them for operator new, and
// Eigen's and Bullet's aligned allocators call malloc), so nothing reaches
// the heap unseen; its own executable, because of that.
#include <gtest/gtest.h>

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "app/session.hpp"
#include "devices/emulation/operator_hand.hpp"
#include "scenes/registry.hpp"
#include "devices/falcon/falcon_device.hpp"
#include "engine/haptic_runtime.hpp"
#include "tests/support/emulated_falcon.hpp"
#include "tests/support/function_task.hpp"
#include "tests/support/session.hpp"

// the sanitizers bring allocators of their own: there the count is left to the plain build
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define FALCONRY_COUNTS_ALLOCATIONS 1
#endif

namespace {
thread_local bool t_in_tick = false;
std::atomic<long> g_allocations{0};
std::atomic<long> g_ticks{0};
std::atomic<bool> g_counting{false};

[[maybe_unused]] void note() {
  if (t_in_tick && g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#ifdef FALCONRY_COUNTS_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

extern "C" {
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  note();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : ENOMEM;
}
}
#endif

namespace falconry::app {
namespace {

// counts inside every tick, on the haptic thread only
class CountingProbe final : public engine::TickProbe {
 public:
  void begin() override { t_in_tick = true; }
  void end() override {
    t_in_tick = false;
    if (g_counting.load(std::memory_order_relaxed)) g_ticks.fetch_add(1, std::memory_order_relaxed);
  }
};

struct Counted {
  long allocations = 0;
  long ticks = 0;
};

// `seconds` of the scene on the device, recorded; allocations counted from `warm_s` on
Counted run(const std::string& scene, const std::string& device, double warm_s, double seconds) {
  CountingProbe probe;
  SessionOptions o = testing::simulated();
  o.config.out = testing::temp("no_allocation");
  o.scripted = true;
  o.record_csv = o.config.out / "rows.csv";
  o.probe = &probe;
  Session session(o);
  std::string error;
  EXPECT_TRUE(session.open(scene, device, error)) << error;
  EXPECT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  testing::run_until(session, warm_s);  // first-time paths (Bullet's first contacts, buffers) may allocate
  g_allocations.store(0);
  g_ticks.store(0);
  g_counting.store(true);
  testing::run_for(session, seconds);
  g_counting.store(false);
  session.close();
  EXPECT_GT(session.run_rows(), static_cast<std::uint64_t>(1000 * (warm_s + seconds)) - 10) << "and it recorded";
  std::filesystem::remove_all(o.config.out);
  return Counted{g_allocations.load(), g_ticks.load()};
}

class NoAllocation : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

#ifndef FALCONRY_COUNTS_ALLOCATIONS
#define GTEST_SKIP_UNCOUNTED() GTEST_SKIP() << "a sanitizer's allocator: counted in the plain build"
#else
#define GTEST_SKIP_UNCOUNTED()
#endif

TEST_P(NoAllocation, AWholeTickOfTheSceneOnTheDeviceAllocatesNothing) {
  GTEST_SKIP_UNCOUNTED();
  const auto& [scene, device] = GetParam();
  const Counted c = run(scene, device, 1.5, 4.0);
  EXPECT_GT(c.ticks, 3500) << "the ticks were counted";
  EXPECT_EQ(c.allocations, 0) << scene << " on " << device << ": " << c.allocations << " allocations in " << c.ticks
                              << " ticks";
}

INSTANTIATE_TEST_SUITE_P(EverySceneOnEveryEmulatedDevice, NoAllocation,
                         ::testing::Combine(::testing::Values("wall", "ball-beam", "needle"),
                                            ::testing::Values("emulated", "emulated-dual-falcon",
                                                              "emulated-falcon-wrist")),
                         [](const auto& param_info) {
                           std::string name = std::get<0>(param_info.param) + "_on_" + std::get<1>(param_info.param);
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

// the count works, through the runtime: a task that allocates is seen every tick
TEST(NoAllocationProbe, SeesATaskThatAllocatesInEveryTick) {
  GTEST_SKIP_UNCOUNTED();
  SimulatedClock clock;
  testing::EmulatedFalcon f(clock, testing::strokes_then_hold());
  devices::FalconDevice device(f.driver, testing::test_firmware());
  ASSERT_TRUE(device.start(clock));
  testing::FunctionTask allocating([](const devices::DeviceSample&, double t, double) {
    const std::string note = "t = " + std::to_string(t) + " s, and a string too long to keep inside itself";
    return Wrench{Vec3(1e-9 * static_cast<double>(note.size()), 0, 0), Vec3::Zero()};
  });
  CountingProbe probe;
  engine::RuntimeOptions o;
  o.probe = &probe;
  engine::HapticRuntime rt(clock, device, allocating, o);
  g_allocations.store(0);
  g_ticks.store(0);
  g_counting.store(true);
  rt.start();
  while (rt.running() && rt.latest().t_s < 0.5) std::this_thread::sleep_for(std::chrono::microseconds(200));
  rt.stop();
  g_counting.store(false);
  EXPECT_GT(g_ticks.load(), 400);
  EXPECT_GE(g_allocations.load(), g_ticks.load() - 5) << "one a tick (the task runs once the position is valid)";
}

// the counter itself
TEST(NoAllocationProbe, SeesAnAllocationInATick) {
  GTEST_SKIP_UNCOUNTED();
  CountingProbe probe;
  g_allocations.store(0);
  g_counting.store(true);
  probe.begin();
  void* p = std::malloc(64);
  std::string s(100, 'x');
  probe.end();
  g_counting.store(false);
  std::free(p);
  EXPECT_GE(g_allocations.load(), 2);
}

}  // namespace
}  // namespace falconry::app
