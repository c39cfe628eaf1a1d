// Test support: a HapticTask from a function of the sample (a scene without
// parameters, view or faults), for runtime tests that need only a wrench.
#pragma once

#include <functional>
#include <utility>

#include "engine/haptic_task.hpp"

namespace falconry::testing {

class FunctionTask final : public engine::HapticTask {
 public:
  using Tick = std::function<Wrench(const devices::DeviceSample&, double t_s, double dt_s)>;
  explicit FunctionTask(Tick tick) : tick_(std::move(tick)) {}
  void apply(const engine::ParamValues& values) override {
    last_params = values;
    ++applied;
  }
  Wrench tick(const devices::DeviceSample& s, double t_s, double dt_s) override { return tick_(s, t_s, dt_s); }
  void annotate(engine::HapticSnapshot&) const override {}
  std::uint32_t faults() const override { return faults_bits; }

  engine::ParamValues last_params{};
  int applied = 0;
  std::uint32_t faults_bits = 0;

 private:
  Tick tick_;
};

}  // namespace falconry::testing
