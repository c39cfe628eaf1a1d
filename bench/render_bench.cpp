// Headless frames per second at 640x480 through OSMesa (llvmpipe): each scene
// drawn from a snapshot, with its shadow pass, read back as an image (what a
// headless run writes, before PNG encoding). The scene is ticked first with
// the master pressed in, so the wall is touched and the needle dimples the
// skin (its surface grid is rebuilt every frame). Target: >= 30 frames/s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <stdexcept>

#include "engine/render/offscreen.hpp"
#include "engine/render/renderer.hpp"
#include "scenes/registry.hpp"

namespace {

using namespace falconry;

void BM_HeadlessFrame640x480(benchmark::State& state) {
  std::string error;
  auto context = engine::OffscreenContext::create(640, 480, error);
  engine::Renderer renderer;
  if (!context || !renderer.init(error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const scenes::SceneKind& kind = scenes::scene_kinds()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(kind.name);
  auto scene = kind.defaults()->make();
  scene->attach(5);
  devices::DeviceSample d;
  d.valid = true;
  for (int i = 0; i < 3000; ++i) {
    d.position_m = Vec3(-0.021 * std::min(1.0, i / 1000.0), 0.0, -0.02 * std::min(1.0, i / 2000.0));
    (void)scene->tick(d, 0.001 * i, 0.001);
  }
  engine::HapticSnapshot s;
  scene->annotate(s);
  s.tool_position_m = d.position_m;
  s.force_N = Vec3(2.0, 0.0, 0.0);
  engine::OrbitCamera camera;
  scene->home_camera(camera);
  for (auto _ : state) {
    engine::DrawList frame;
    scene->draw(s, frame);
    camera.orbit(0.01f, 0.0f);
    renderer.render(frame, engine::render_view(camera.view(), 640, 480), 640, 480);
    benchmark::DoNotOptimize(context->read());
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HeadlessFrame640x480)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
