// The engine's own work per tick, without devices: safety, the admittance
// controller, the coupling, publishing a snapshot and recording it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "core/exchange.hpp"
#include "engine/loop_statistics.hpp"
#include "engine/passivity_observer.hpp"
#include "engine/safety.hpp"
#include "engine/snapshot.hpp"
#include "engine/teleoperation.hpp"

namespace {

using namespace falconry;
using namespace falconry::engine;

void BM_EngineTick(benchmark::State& state) {
  ForceGuard guard;
  guard.start(Nanos{0});
  AdmittanceController admittance;
  admittance.reset(Vec3::Zero(), Eigen::Quaterniond::Identity());
  const CouplingGains gains = coupling_preset_coupled();
  TripleBuffer<HapticSnapshot> snapshots;
  auto ring = std::make_unique<SpscRing<HapticSnapshot, 1024>>();
  const Nanos T = std::chrono::milliseconds(1);
  std::int64_t k = 0;
  for (auto _ : state) {
    const double t = double(k) * 1e-3;
    const Vec3 x_master(0.01 * std::sin(t), 0.02 * std::cos(t), 0.0);
    const Eigen::Quaterniond q_master(Eigen::AngleAxisd(0.1 * std::sin(t), Vec3::UnitZ()));
    const CouplingWrench c = coupling(gains, x_master, Vec3::Zero(), admittance.position_m(), admittance.velocity_m_s(),
                                      q_master, Vec3::Zero(), admittance.orientation(), admittance.angular_velocity_rad_s());
    admittance.step(x_master, q_master, c.slave_force_N, c.slave_torque_Nm, 1e-3);
    const Wrench out = guard.filter(Wrench{c.master_force_N, c.master_torque_Nm}, Nanos{k * 1'000'000}, T, T);
    HapticSnapshot& s = snapshots.back();
    s.tick = static_cast<std::uint64_t>(k);
    s.force_N = out.force_N;
    s.torque_Nm = out.torque_Nm;
    snapshots.publish();
    ring->push(s);
    benchmark::DoNotOptimize(ring->pop());
    ++k;
  }
}
BENCHMARK(BM_EngineTick);

// The passivity observer on one port, a tick's worth: the pose in (a
// translation and a turn), the wrench out; Arg 1 adds the passivity
// controller's wrench (the observer kept negative, so it works every tick).
// Target: under 0.2 us a tick (DESIGN.md).
void BM_PassivityObserverTick(benchmark::State& state) {
  PassivityObserver o;
  const bool controller = state.range(0) != 0;
  std::int64_t k = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const double t = double(k) * 1e-3;
    const Vec3 p(0.01 * std::sin(t), 0.02 * std::cos(t), 0.0);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * std::sin(t), Vec3::UnitZ()));
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(q);
    o.observe(p, q);
    Vec3 f = -2000.0 * p, tau = Vec3(0, 0, 0.3 * std::sin(t + 0.5));
    if (controller) {
      const PassivityControl c = passivity_control(o, 1e-3);
      f += c.wrench.force_N;
      tau += c.wrench.torque_Nm;
    }
    o.sent(f, tau);
    sum += o.energy().total_J();
    ++k;
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_PassivityObserverTick)->Arg(0)->Arg(1);

// What the haptic thread pays once a second to publish the loop's figures to
// the panel: a summary of its histograms after a minute of ticks. Arg: one
// tick in this many is 15 ms late (0: none), so the percentiles' walk through
// the bins goes far.
void BM_LoopSummaryOnceASecond(benchmark::State& state) {
  using namespace std::chrono;
  LoopStatistics stats(microseconds(1000));
  Nanos t{0};
  const int late_every = static_cast<int>(state.range(0));
  for (int i = 0; i < 60000; ++i) {
    t += microseconds(1000 + (i % 7) * 3 + (late_every && i % late_every == 0 ? 15000 : 0));
    stats.record(t, t + microseconds(i % 11), microseconds(5 + i % 3));
  }
  for (auto _ : state) benchmark::DoNotOptimize(stats.summary());
}
BENCHMARK(BM_LoopSummaryOnceASecond)->Arg(0)->Arg(500)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
