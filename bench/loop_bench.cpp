// Loop timing in real time: the product's haptic runtime (an emulated Falcon
// and the virtual wall) beside a busy "render" thread on the other core.
// Target (DESIGN.md): p99.9 period error <= 100 us and no period over 2 ms,
// over 60 s at 1 kHz.
//   build/bench/loop_bench [seconds] [spin_us]
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "devices/falcon_emulator.hpp"
#include "devices/haptic_device.hpp"
#include "devices/scripted_hand.hpp"
#include "engine/clock.hpp"
#include "engine/haptic_runtime.hpp"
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
  FalconDevice device(driver, std::vector<std::uint8_t>(1000, 0x5A));
  if (Status s = device.start(clock); !s) {
    std::fprintf(stderr, "loop_bench: %s\n", s.message().c_str());
    return 1;
  }
  const scenes::VirtualWallParams wall;
  engine::RuntimeOptions options;
  options.request_realtime = true;
  options.duration = std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(seconds));
  engine::HapticRuntime runtime(
      clock, device,
      [&](const DeviceSample& s, double, double) {
        return engine::Wrench{scenes::wall_force(wall, s.position_m, s.velocity_m_s).force_N, Vec3::Zero()};
      },
      options);

  runtime.start();
  // the render thread: ~75% of a core in 12 ms frames, reading the newest snapshot
  std::uint64_t frames = 0;
  double sink = 0.0;
  while (runtime.running()) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(12);
    while (std::chrono::steady_clock::now() < until) {
      const auto& s = runtime.latest();
      for (int i = 0; i < 200; ++i) sink += std::sin(sink + s.force_N.x() + i);
    }
    ++frames;
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  runtime.stop();
  if (const auto rt = runtime.realtime()) std::printf("real-time: %s\n", rt->to_string().c_str());
  std::printf("render: %llu frames (%g)\n", static_cast<unsigned long long>(frames), sink * 0.0);
  std::printf("loop: %s\n", runtime.summary().to_string().c_str());
  return 0;
}
