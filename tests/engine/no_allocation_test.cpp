// The real-time path allocates nothing: this program replaces the global
// operator new with a counting one and runs whole ticks (device read, scene,
// safety, device write, snapshot, record) of all three devices over their
// emulators. Its own executable, because of the replaced operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "devices/emulation/falcon_emulator.hpp"
#include "devices/composite/dual_falcon_device.hpp"
#include "devices/composite/falcon_wrist_device.hpp"
#include "devices/falcon/falcon_device.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "devices/wrist/wrist_emulator.hpp"
#include "core/clock.hpp"
#include "core/exchange.hpp"
#include "engine/safety.hpp"
#include "engine/snapshot.hpp"
#include "scenes/wall/virtual_wall.hpp"
#include "tests/support/emulated_falcon.hpp"

// GCC pairs the replaced operators with the built-in ones when it inlines and
// warns of a mismatch that is not there: both sides here use malloc and free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace falconry::engine {
namespace {

using namespace falconry::devices;

using falconry::testing::EmulatedFalcon;
using falconry::testing::test_firmware;

HandTrajectory strokes() { return falconry::testing::strokes_then(exploring_circle()); }

// whole ticks of `device`; returns the allocations counted during them
long allocations_in_ticks(Clock& clock, SimulatedClock& sim, HapticDevice& device, int ticks) {
  ForceGuard guard;
  guard.start(clock.now());
  scenes::VirtualWallParams wall;
  TripleBuffer<HapticSnapshot> snapshots;
  auto ring = std::make_unique<SpscRing<HapticSnapshot, 256>>();
  const Nanos T = std::chrono::milliseconds(1);
  auto tick = [&] {
    sim.advance(T);
    device.read(clock.now());
    const DeviceSample& s = device.sample();
    Wrench w{scenes::wall_force(wall, s.position_m, s.velocity_m_s).force_N, Vec3(0.01, 0.005, 0.0)};
    const Wrench out = guard.filter(w, clock.now(), T, T);
    device.write(out.force_N, out.torque_Nm);
    HapticSnapshot& snap = snapshots.back();
    snap.tool_position_m = s.position_m;
    snap.force_N = device.output().force_N;
    snapshots.publish();
    ring->push(snap);
    (void)ring->pop();
  };
  for (int k = 0; k < 100; ++k) tick();  // warm-up: first-time paths may allocate
  g_allocations.store(0);
  g_counting.store(true);
  for (int k = 0; k < ticks; ++k) tick();
  g_counting.store(false);
  return g_allocations.load();
}

TEST(NoAllocation, FalconTick) {
  SimulatedClock clock;
  EmulatedFalcon f(clock, strokes());
  FalconDevice device(f.driver, test_firmware());
  ASSERT_TRUE(device.start(clock));
  EXPECT_EQ(allocations_in_ticks(clock, clock, device, 5000), 0);
  EXPECT_TRUE(device.sample().valid);
}

TEST(NoAllocation, DualFalconTick) {
  SimulatedClock clock;
  EmulatedFalcon a(clock, strokes()), b(clock, strokes());
  DualFalconDevice device({&a.driver, &b.driver}, seed_dual_falcon_geometry(), test_firmware());
  ASSERT_TRUE(device.start(clock));
  EXPECT_EQ(allocations_in_ticks(clock, clock, device, 5000), 0);
  EXPECT_TRUE(device.sample().valid);
}

TEST(NoAllocation, FalconWristTick) {
  SimulatedClock clock;
  EmulatedFalcon f(clock, strokes());
  WristParams params;
  WristEmulator wrist_emu(params, clock);
  WristDriver wrist(params, wrist_emu);
  FalconWristDevice device(f.driver, wrist, params, test_firmware());
  ASSERT_TRUE(device.start(clock));
  EXPECT_EQ(allocations_in_ticks(clock, clock, device, 5000), 0);
  EXPECT_TRUE(device.sample().valid);
}

}  // namespace
}  // namespace falconry::engine
