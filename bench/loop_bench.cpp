// Loop timing in real time: the product's haptic runtime (an emulated Falcon
// and the wall scene) beside the product's renderer drawing that scene from
// the newest snapshot through OSMesa (llvmpipe), as fast as it can.
// Target (DESIGN.md): p99.9 period error <= 100 us and no period over 2 ms,
// over 60 s at 1 kHz.
//   build/bench/loop_bench [seconds] [spin_us] [haptic_cpu]
// With haptic_cpu, the haptic thread is pinned there and the renderer to the other CPU.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "devices/emulation/falcon_emulator.hpp"
#include "devices/composite/dual_falcon_device.hpp"
#include "devices/composite/falcon_wrist_device.hpp"
#include "devices/falcon/falcon_device.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "core/clock.hpp"
#include "engine/haptic_runtime.hpp"
#include "engine/render/offscreen.hpp"
#include "engine/render/renderer.hpp"
#include "scenes/wall/wall_scene.hpp"

using namespace falconry;
using namespace falconry::devices;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const int spin_us = argc > 2 ? std::atoi(argv[2]) : 0;
  const int haptic_cpu = argc > 3 ? std::atoi(argv[3]) : -1;
  RealTimeClock clock{std::chrono::microseconds(spin_us)};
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
  scenes::WallScene scene;
  engine::RuntimeOptions options;
  options.request_realtime = true;
  options.cpu = haptic_cpu;
  options.duration = from_seconds(seconds);
  engine::HapticRuntime runtime(clock, device, scene, options);
  std::string error;
  // the renderer (and llvmpipe's threads, started with its context) off the haptic CPU
  if (haptic_cpu >= 0 && !engine::avoid_cpu(haptic_cpu, error)) std::fprintf(stderr, "render: %s\n", error.c_str());
  auto context = engine::OffscreenContext::create(640, 480, error);
  engine::Renderer renderer;
  if (!context || !renderer.init(error)) {
    std::fprintf(stderr, "loop_bench: %s\n", error.c_str());
    return 1;
  }
  engine::OrbitCamera camera;
  scene.home_camera(camera);

  runtime.start();
  // the render thread: this one, drawing frames back to back from the newest snapshot
  std::uint64_t frames = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (runtime.running()) {
    engine::DrawList frame;
    scene.draw(runtime.latest(), frame);
    camera.orbit(0.01f, 0.0f);
    renderer.render(frame, engine::render_view(camera.view(), 640, 480), 640, 480);
    (void)context->read();
    ++frames;
  }
  const double render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  runtime.stop();
  if (const auto rt = runtime.realtime()) std::printf("real-time: %s\n", rt->to_string().c_str());
  std::printf("render: %llu frames, %.1f frames/s\n", static_cast<unsigned long long>(frames), frames / render_s);
  std::printf("loop: %s\n", runtime.summary().to_string().c_str());
  return 0;
}
