// The time source every device, emulator and loop is given, and its two
// implementations: a monotonic real-time clock for people and hardware, and a
// simulated clock whose sleeps advance instantly, so tests are fast and
// deterministic.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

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
inline Nanos from_seconds(double s) { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }

// CLOCK_MONOTONIC with absolute-deadline sleeps (clock_nanosleep TIMER_ABSTIME).
// With a spin margin it sleeps until `spin` before the deadline and busy-waits
// the rest, trading a little CPU for a tighter period.
class RealTimeClock final : public Clock {
 public:
  explicit RealTimeClock(Nanos spin = Nanos{0}) : spin_(spin) {}
  Nanos now() const override;
  void sleep_until(Nanos t) override;

 private:
  Nanos spin_;
};

// Time moves only when someone sleeps: sleep_until(t) jumps to t at once. Ten
// simulated seconds cost what the work in them costs, and every run is the same.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(Nanos start = Nanos{0}) : now_(start.count()) {}
  Nanos now() const override { return Nanos{now_.load(std::memory_order_acquire)}; }
  void sleep_until(Nanos t) override;
  void advance(Nanos d) { sleep_until(now() + d); }

 private:
  std::atomic<std::int64_t> now_;
};

}  // namespace falconry
