// Each gain-tuning demo's wall time on the emulated devices, as a user runs
// it (the whole sweep, no files written): the issue asks for well under a
// minute. Args: the haptic rate.
#include <benchmark/benchmark.h>

#include <sstream>
#include <string>

#include "app/zwidth_demo.hpp"

namespace {

using namespace falconry;

void zwidth(benchmark::State& state, const char* device, const char* hand) {
  app::ZWidthOptions o;
  o.device = device;
  o.hand = hand;
  o.config.rate_hz = static_cast<double>(state.range(0));
  for (auto _ : state) {
    app::ZWidthResult r;
    std::ostringstream out;
    std::string error;
    if (!app::run_zwidth(o, r, out, error)) state.SkipWithError(error.c_str());
    benchmark::DoNotOptimize(r.max_stable_K_at_B0_N_m);
  }
}

void BM_ZWidthFalconAlone(benchmark::State& s) { zwidth(s, "emulated", "none"); }
void BM_ZWidthStylusSoftHand(benchmark::State& s) { zwidth(s, "emulated-dual-falcon", "soft"); }
void BM_ZWidthWristFirmHand(benchmark::State& s) { zwidth(s, "emulated-falcon-wrist", "firm"); }
BENCHMARK(BM_ZWidthFalconAlone)->Arg(1000)->Arg(4000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_ZWidthStylusSoftHand)->Arg(1000)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_ZWidthWristFirmHand)->Arg(1000)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
