// Falcon kinematics and protocol costs. Targets (DESIGN.md): warm FK median
// <= 1 us and, on a 0.2 m/s path, at most two evaluations of the inverse
// kinematics a solve (the counter `evaluations`: per solve, on average).
//   build/bench/falcon_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "devices/falcon/falcon_kinematics.hpp"
#include "devices/falcon/falcon_protocol.hpp"

namespace {

using namespace falconry;
using namespace falconry::devices;

const FalconModel& model() {
  static const FalconModel m;
  return m;
}

// A 0.2 m/s circle with a vertical wobble, sampled at 1 kHz: what a warm start sees.
std::vector<Vec3> trajectory_angles() {
  std::vector<Vec3> out;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 1e-3;
    const Vec3 p(0.03 * std::cos(6.0 * t), 0.03 * std::sin(6.0 * t), 0.12 + 0.02 * std::sin(3.0 * t));
    FalconIk ik;
    inverse_kinematics(model(), p, ik);
    out.push_back(ik.theta_rad);
  }
  return out;
}

std::vector<Vec3> random_points(int n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-0.05, 0.05), z(0.08, 0.16);
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < n) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    FalconIk ik;
    if (inverse_kinematics(model(), p, ik) == IkStatus::ok && model().within_travel(ik.theta_rad)) out.push_back(p);
  }
  return out;
}

// the same angles rounded to whole encoder counts, as a Falcon reports them
std::vector<Vec3> encoder_angles() {
  std::vector<Vec3> out = trajectory_angles();
  for (Vec3& theta : out)
    for (int k = 0; k < 3; ++k) theta[k] = encoder_to_angle_rad(model(), std::round(angle_to_encoder(model(), theta[k])));
  return out;
}

void warm_solves(benchmark::State& state, const std::vector<Vec3>& angles) {
  FalconFkState fk;
  std::size_t i = 0;
  std::int64_t evaluations = 0, solves = 0;
  for (auto _ : state) {
    FkResult r = forward_kinematics(model(), angles[i], fk);
    benchmark::DoNotOptimize(r);
    evaluations += r.iterations;
    ++solves;
    i = (i + 1) % angles.size();
    if (i == 0) fk.warm = false;  // the wrap-around jump is not a tick
  }
  state.counters["evaluations"] = static_cast<double>(evaluations) / static_cast<double>(std::max<std::int64_t>(1, solves));
}

void BM_ForwardKinematicsWarm(benchmark::State& state) { warm_solves(state, trajectory_angles()); }
BENCHMARK(BM_ForwardKinematicsWarm);

void BM_ForwardKinematicsWarmEncoderCounts(benchmark::State& state) { warm_solves(state, encoder_angles()); }
BENCHMARK(BM_ForwardKinematicsWarmEncoderCounts);

void BM_ForwardKinematicsCold(benchmark::State& state) {
  std::vector<Vec3> angles;
  for (const Vec3& p : random_points(1000)) {
    FalconIk ik;
    inverse_kinematics(model(), p, ik);
    angles.push_back(ik.theta_rad);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    FalconFkState cold;
    FkResult r = forward_kinematics(model(), angles[i], cold);
    benchmark::DoNotOptimize(r);
    i = (i + 1) % angles.size();
  }
}
BENCHMARK(BM_ForwardKinematicsCold);

void BM_InverseKinematics(benchmark::State& state) {
  const auto points = random_points(1000);
  std::size_t i = 0;
  FalconIk ik;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inverse_kinematics(model(), points[i], ik));
    benchmark::DoNotOptimize(ik);
    i = (i + 1) % points.size();
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_ForwardJacobian(benchmark::State& state) {
  const auto points = random_points(1000);
  std::vector<FalconIk> iks(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) inverse_kinematics(model(), points[k], iks[k]);
  std::size_t i = 0;
  Mat3 J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_jacobian(iks[i], J));
    benchmark::DoNotOptimize(J);
    i = (i + 1) % iks.size();
  }
}
BENCHMARK(BM_ForwardJacobian);

void BM_ForceToMotorCommands(benchmark::State& state) {
  FalconIk ik;
  inverse_kinematics(model(), Vec3(0.01, 0.02, 0.12), ik);
  Mat3 J;
  forward_jacobian(ik, J);
  Vec3 f(1.0, -2.0, 0.5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    MotorCommands c = motor_commands(joint_torques_Nm(J, f));
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_ForceToMotorCommands);

void BM_EncodeCommand(benchmark::State& state) {
  FalconCommand c;
  c.motor = {1234, -2345, 4095};
  c.leds = kLedGreen;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    FalconPacket p = encode_command(c);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_EncodeCommand);

void BM_ParseAndDecodeReport(benchmark::State& state) {
  FalconReport r;
  r.encoder = {-300, 120, 1700};
  r.homed = {true, true, true};
  const FalconPacket p = encode_report(r);
  FalconFrameParser parser(is_report_frame);
  for (auto _ : state) {
    FalconReport out;
    parser.feed(p, [&](const FalconPacket& f) { out = *decode_report(f); });
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ParseAndDecodeReport);

}  // namespace

BENCHMARK_MAIN();
