// The time source every device, emulator and loop is given.
//
// Declared here, below the engine, because drivers and emulators need time
// (handshake timeouts, homing, the emulator's physics); the engine provides the
// implementations: a monotonic real-time clock, and a simulated clock whose
// sleeps advance instantly so tests are fast and deterministic.
#pragma once

#include <chrono>

namespace falconry {

using Nanos = std::chrono::nanoseconds;

class Clock {
 public:
  virtual ~Clock() = default;
  // time since the clock's epoch
  virtual Nanos now() const = 0;
  // returns at (or, for a real clock, just after) the absolute time t
  virtual void sleep_until(Nanos t) = 0;

  void sleep_for(Nanos d) { sleep_until(now() + d); }
};

inline double to_seconds(Nanos t) { return std::chrono::duration<double>(t).count(); }

}  // namespace falconry
