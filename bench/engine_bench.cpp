// The engine's own work per tick, without devices: safety, the admittance
// controller, the coupling, publishing a snapshot and recording it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "engine/exchange.hpp"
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

}  // namespace

BENCHMARK_MAIN();
