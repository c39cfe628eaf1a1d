// One tick of each scene's own work, compute only: the wall's force law, the
// ball and beam's plate pose, Bullet step, contact wrench, rounds and the
// displayed torque, and the needle's teleoperation (scaling, admittance,
// coupling, the arm's inverse kinematics and servo, the tissue, the sensor).
// Target (DESIGN.md): median <= 20 us; at 4 kHz, the top of --rate, the
// median leaves 75 % of the 250 us period free (free_%).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/wall/wall_scene.hpp"

namespace {

using namespace falconry;

// each iteration's own time, for the tail the median hides (DESIGN.md: p99.9 <= 50 us)
class TickTimes {
 public:
  void start() { t0_ = std::chrono::steady_clock::now(); }
  void stop() { us_.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0_).count()); }
  // with the haptic rate's period: how much of it the median tick leaves
  // free (target at 4 kHz: 75 % of its 250 us)
  void report(benchmark::State& state, double rate_hz = 0.0) {
    if (us_.empty()) return;
    std::sort(us_.begin(), us_.end());
    const double median = us_[us_.size() / 2];
    state.counters["p50_us"] = median;
    if (rate_hz > 0.0) state.counters["free_%"] = 100.0 * (1.0 - median * 1e-6 * rate_hz);
    state.counters["p99.9_us"] = us_[static_cast<std::size_t>(0.999 * static_cast<double>(us_.size() - 1))];
    state.counters["max_us"] = us_.back();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
  std::vector<double> us_;
};

devices::DeviceSample swaying(double t) {
  devices::DeviceSample d;
  d.valid = true;
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * std::sin(3.0 * t), Vec3::UnitX()) *
                                     Eigen::AngleAxisd(0.05 * std::cos(2.0 * t), Vec3::UnitY()));
  d.position_m = Vec3(0.01 * std::sin(t), 0.01 * std::cos(t), 0.0);
  return d;
}

// every scene at 1 kHz and at 4 kHz, the top of --rate (the period its
// Bullet step and filters are given is the rate's)
constexpr std::int64_t kRates[] = {1000, 4000};
void rates(benchmark::internal::Benchmark* b, const char* first_name = nullptr, std::vector<std::int64_t> first = {}) {
  b->ArgNames(first.empty() ? std::vector<std::string>{"rate"} : std::vector<std::string>{first_name, "rate"});
  if (first.empty())
    for (std::int64_t r : kRates) b->Args({r});
  for (std::int64_t f : first)
    for (std::int64_t r : kRates) b->Args({f, r});
}

// ticks `scene` at `rate` with the sample `pose(t)` gives, timing each tick
template <class Scene, class Pose>
void tick_at(benchmark::State& state, Scene& scene, double rate, Pose pose) {
  const double dt = 1.0 / rate;
  double t = 0.0;
  TickTimes times;
  for (auto _ : state) {
    t += dt;
    const devices::DeviceSample d = pose(t);
    times.start();
    benchmark::DoNotOptimize(scene.tick(d, t, dt));
    times.stop();
  }
  times.report(state, rate);
}

void BM_BallBeamTick(benchmark::State& state) {
  scenes::BallBeamScene scene;
  scene.attach(static_cast<int>(state.range(0)));
  tick_at(state, scene, static_cast<double>(state.range(1)), swaying);
  state.counters["falls"] = scene.rounds();
}
BENCHMARK(BM_BallBeamTick)->Apply([](benchmark::internal::Benchmark* b) { rates(b, "dof", {6, 3}); })->Unit(benchmark::kMicrosecond);

void BM_WallTick(benchmark::State& state) {
  scenes::WallScene scene;
  tick_at(state, scene, static_cast<double>(state.range(0)), swaying);
}
BENCHMARK(BM_WallTick)->Apply([](benchmark::internal::Benchmark* b) { rates(b); })->Unit(benchmark::kMicrosecond);

// in and out of the phantom every 12.6 s, swaying and nodding a little:
// the tip spends most of its time in the skin or the wax
void BM_NeedleTick(benchmark::State& state) {
  scenes::NeedleConfig c;
  c.scheme = state.range(0) ? scenes::TeleoperationScheme::kCoupled : scenes::TeleoperationScheme::kUncoupled;
  scenes::NeedleScene scene(c);
  scene.attach(5);
  tick_at(state, scene, static_cast<double>(state.range(1)), [](double t) {
    devices::DeviceSample d = swaying(t);
    d.position_m.z() = -0.02 * (1.0 - std::cos(0.5 * t));
    d.position_m.x() *= 0.1;
    d.position_m.y() *= 0.1;
    return d;
  });
  state.counters["holes"] = static_cast<double>(scene.phantom().holes().size());
  state.counters["slave_fault"] = scene.slave_fault();
}
BENCHMARK(BM_NeedleTick)->Apply([](benchmark::internal::Benchmark* b) { rates(b, "coupled", {0, 1}); })->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
