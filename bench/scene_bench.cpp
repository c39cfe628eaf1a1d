// One tick of each scene's own work, compute only: the wall's force law, the
// ball and beam's plate pose, Bullet step, contact wrench, rounds and the
// displayed torque, and the needle's teleoperation (scaling, admittance,
// coupling, the arm's inverse kinematics and servo, the tissue, the sensor).
// Target (DESIGN.md): median <= 20 us.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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
  void report(benchmark::State& state) {
    if (us_.empty()) return;
    std::sort(us_.begin(), us_.end());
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

void BM_BallBeamTick(benchmark::State& state) {
  scenes::BallBeamScene scene;
  scene.attach(static_cast<int>(state.range(0)));
  double t = 0.0;
  TickTimes times;
  for (auto _ : state) {
    t += 0.001;
    const devices::DeviceSample d = swaying(t);
    times.start();
    benchmark::DoNotOptimize(scene.tick(d, t, 0.001));
    times.stop();
  }
  times.report(state);
  state.counters["falls"] = scene.rounds();
}
BENCHMARK(BM_BallBeamTick)->Arg(6)->Arg(3)->Unit(benchmark::kMicrosecond);

void BM_WallTick(benchmark::State& state) {
  scenes::WallScene scene;
  double t = 0.0;
  for (auto _ : state) {
    t += 0.001;
    benchmark::DoNotOptimize(scene.tick(swaying(t), t, 0.001));
  }
}
BENCHMARK(BM_WallTick)->Unit(benchmark::kMicrosecond);

// in and out of the phantom every 12.6 s, swaying and nodding a little:
// the tip spends most of its time in the skin or the wax
void BM_NeedleTick(benchmark::State& state) {
  scenes::NeedleConfig c;
  c.scheme = state.range(0) ? scenes::TeleoperationScheme::kCoupled : scenes::TeleoperationScheme::kUncoupled;
  scenes::NeedleScene scene(c);
  scene.attach(5);
  double t = 0.0;
  TickTimes times;
  for (auto _ : state) {
    t += 0.001;
    devices::DeviceSample d = swaying(t);
    d.position_m.z() = -0.02 * (1.0 - std::cos(0.5 * t));
    d.position_m.x() *= 0.1;
    d.position_m.y() *= 0.1;
    times.start();
    benchmark::DoNotOptimize(scene.tick(d, t, 0.001));
    times.stop();
  }
  times.report(state);
  state.counters["holes"] = static_cast<double>(scene.phantom().holes().size());
  state.counters["slave_fault"] = scene.slave_fault();
}
BENCHMARK(BM_NeedleTick)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
