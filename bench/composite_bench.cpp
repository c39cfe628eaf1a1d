// One tick of each composite device's mapping. Target (issue 3): median <= 5 us.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "devices/composite/composite_mapping.hpp"

namespace {

using namespace falconry;
using namespace falconry::devices;

const FalconModel& model() {
  static const FalconModel m;
  return m;
}

Vec3 angles_at(const Vec3& device_p) {
  FalconIk ik;
  inverse_kinematics(model(), device_to_mechanism(model(), device_p), ik);
  return ik.theta_rad;
}

// both grips moving on 1 kHz samples of slow circles, as a hand moves them
void BM_DualFalconTick(benchmark::State& state) {
  std::vector<std::array<Vec3, 2>> angles;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 1e-3;
    angles.push_back({angles_at(Vec3(0.01 * std::sin(3 * t), 0.015 * std::cos(3 * t), 0.01 * std::sin(2 * t))),
                      angles_at(Vec3(0.012 * std::cos(3 * t), -0.01 * std::sin(2 * t), 0.01 * std::cos(3 * t)))});
  }
  DualFalconMapping mapping(model(), seed_dual_falcon_geometry());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mapping.update(angles[i]));
    const DualMotorCommands& c = mapping.render(Vec3(0.5, -1.0, 2.0), Vec3(0.05, 0.02, 0.01));
    benchmark::DoNotOptimize(c);
    i = (i + 1) % angles.size();
  }
}
BENCHMARK(BM_DualFalconTick);

void BM_FalconWristTick(benchmark::State& state) {
  std::vector<Vec3> falcon, wrist;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 1e-3;
    falcon.push_back(angles_at(Vec3(0.01 * std::sin(3 * t), 0.015 * std::cos(3 * t), 0.01 * std::sin(2 * t))));
    wrist.push_back(Vec3(0.3 * std::sin(t), 0.2 * std::cos(2 * t), 0.5 * std::sin(3 * t)));
  }
  FalconWristMapping mapping(model(), WristParams{});
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mapping.update(falcon[i], wrist[i]));
    mapping.render(Vec3(0.5, -1.0, 2.0), Vec3(0.05, 0.0, 0.03));
    benchmark::DoNotOptimize(mapping.wrist_currents_A());
    i = (i + 1) % falcon.size();
  }
}
BENCHMARK(BM_FalconWristTick);

}  // namespace

BENCHMARK_MAIN();
