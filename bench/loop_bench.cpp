// Loop timing in real time, with a busy "render" thread on the other core.
// Target (DESIGN.md): p99.9 period error <= 100 us and no period over 2 ms,
// over 60 s at 1 kHz.
//   build/bench/loop_bench [seconds] [spin_us]
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "devices/falcon_emulator.hpp"
#include "devices/falcon_driver.hpp"
#include "devices/scripted_hand.hpp"
#include "engine/clock.hpp"
#include "engine/exchange.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/safety.hpp"
#include "engine/snapshot.hpp"
#include "scenes/virtual_wall.hpp"

using namespace falconry;
using namespace falconry::devices;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const int spin_us = argc > 2 ? std::atoi(argv[2]) : 0;
  engine::RealTimeClock clock{std::chrono::microseconds(spin_us)};
  const FalconModel model;
  FalconEmulator emulator(model, clock);
  ScriptedHand hand(model, homing_stroke_then(exploring_circle()), clock.now());
  emulator.set_actor(&hand);
  FalconDriver driver(model, emulator);
  if (!driver.load_firmware(std::vector<std::uint8_t>(1000, 0x5A)) || !driver.home(clock) || !driver.activate()) {
    std::fprintf(stderr, "loop_bench: the emulated Falcon did not come up\n");
    return 1;
  }

  engine::TripleBuffer<engine::HapticSnapshot> snapshots;
  std::atomic<bool> running{true};
  std::atomic<std::uint64_t> frames{0};
  // the render thread: ~75% of a core in 12 ms frames, reading the newest snapshot
  std::thread render([&] {
    double sink = 0.0;
    while (running.load()) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(12);
      while (std::chrono::steady_clock::now() < until) {
        snapshots.update();
        const auto& s = snapshots.front();
        for (int i = 0; i < 200; ++i) sink += std::sin(sink + s.force_N.x() + i);
      }
      frames.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    std::printf("render: %llu frames (%g)\n", static_cast<unsigned long long>(frames.load()), sink * 0.0);
  });

  std::printf("real-time: %s\n", engine::request_realtime().to_string().c_str());
  engine::ForceGuard guard;
  guard.start(clock.now());
  engine::HapticLoop loop(clock, engine::LoopOptions{1000.0});
  scenes::VirtualWallParams wall;
  loop.run(std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(seconds)),
           [&](const engine::HapticLoop::TickInfo& t) {
             driver.read(t.now);
             const FalconState& st = driver.state();
             const auto c = scenes::wall_force(wall, st.position_m, st.velocity_m_s);
             driver.write(guard.filter(c.force_N, t.now));
             engine::HapticSnapshot& s = snapshots.back();
             s.tick = t.index;
             s.tool_position_m = st.position_m;
             s.force_N = st.force_N;
             snapshots.publish();
             return true;
           });
  running.store(false);
  render.join();
  driver.deactivate();
  std::printf("loop: %s\n", loop.statistics().summary().to_string().c_str());
  std::printf("missed deadlines: %llu\n", static_cast<unsigned long long>(loop.missed_deadlines()));
  return 0;
}
