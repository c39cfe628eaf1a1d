// What the haptic thread runs between reading the device and writing it: a
// scene, or anything else that turns the device's pose into a wrench. The
// runtime calls it from the haptic thread only; everything here is real-time
// (no allocation, no locks, no logging).
#pragma once

#include <array>
#include <cstdint>

#include "core/eigen_types.hpp"
#include "devices/haptic_device.hpp"
#include "engine/snapshot.hpp"

namespace falconry::engine {

// A task's live parameters (its gains), as one set: published whole by the UI
// and taken by the haptic thread between ticks, so no tick sees half an edit.
using ParamValues = std::array<double, kSnapshotParams>;

class HapticTask {
 public:
  virtual ~HapticTask() = default;
  // a new parameter set, between ticks
  virtual void apply(const ParamValues& values) = 0;
  // the wrench at the tool point (device frame) for the device's pose; `t_s`
  // is the time since the loop started, `dt_s` the nominal period
  virtual Wrench tick(const devices::DeviceSample& sample, double t_s, double dt_s) = 0;
  // what the device rendered of this tick's wrench (with the fixtures, after
  // the guard's limits and ramp and the device's own saturation), right after
  // it was written; not called on a tick without a pose (no tick() either)
  virtual void rendered(const Wrench& /*wrench*/) {}
  // the task's state into the tick's snapshot, before it is published and recorded
  virtual void annotate(HapticSnapshot& snapshot) const = 0;
  // faults only the task can see (kFault* bits), as of its last tick
  virtual std::uint32_t faults() const { return 0; }
  // the energy the task's springs hold as of its last tick (a wall's K p^2 / 2),
  // so the passivity observer's count can tell a spring giving back what it
  // took from energy the rendering made; 0 for a task that does not say
  virtual double stored_energy_J() const { return 0.0; }
};

}  // namespace falconry::engine
